"""A small MCAP reader (https://mcap.dev/spec) for ramp's recordings: every
record in file order, zstd chunks decompressed through the system's libzstd
(ctypes; Debian packages no Python MCAP library), and each message decoded
from CDR with its channel's ros2msg schema (the .msg text, then each type it
uses after a line of '=' and "MSG: pkg/Name"). Only what ramp and the bench
write is needed: profile ros2, encodings ros2msg / cdr, chunks uncompressed
or zstd. Primitive arrays decode as numpy arrays, messages as dicts.

  messages(paths, topics=None) -> iterator of (topic, log_time_s, message)"""
import ctypes
import ctypes.util
import struct

import numpy as np

MAGIC = b"\x89MCAP0\r\n"
OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK, OP_FOOTER = 0x03, 0x04, 0x05, 0x06, 0x02

_zstd = None


def zstd_decompress(data, size):
    global _zstd
    if _zstd is None:
        _zstd = ctypes.CDLL(ctypes.util.find_library("zstd") or "libzstd.so.1")
        _zstd.ZSTD_decompress.restype = ctypes.c_size_t
        _zstd.ZSTD_decompress.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_char_p,
                                          ctypes.c_size_t]
        _zstd.ZSTD_isError.argtypes = [ctypes.c_size_t]
    out = ctypes.create_string_buffer(size)
    n = _zstd.ZSTD_decompress(out, size, data, len(data))
    if _zstd.ZSTD_isError(n) or n != size:
        raise ValueError("a zstd chunk does not decompress to its stated size")
    return out.raw[:n]


class _Cursor:
    def __init__(self, buf, at=0):
        self.buf, self.at = buf, at

    def take(self, fmt):
        v = struct.unpack_from("<" + fmt, self.buf, self.at)
        self.at += struct.calcsize("<" + fmt)
        return v[0] if len(v) == 1 else v

    def string(self):
        n = self.take("I")
        s = bytes(self.buf[self.at:self.at + n]).decode()
        self.at += n
        return s

    def blob(self, length_fmt):
        n = self.take(length_fmt)
        b = self.buf[self.at:self.at + n]
        self.at += n
        return b


def _records(buf):
    """(opcode, body) of every record of buf, a file's bytes after the magic or a chunk's."""
    at = 0
    while at + 9 <= len(buf):
        op, n = struct.unpack_from("<BQ", buf, at)
        yield op, buf[at + 9:at + 9 + n]
        at += 9 + n


# ros2msg primitives: struct format (also their CDR size and alignment).
PRIMITIVES = {"bool": "?", "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h",
              "uint16": "H", "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q",
              "float32": "f", "float64": "d"}


def parse_schema(name, text):
    """{type name: [(field, type, array: None | -1 unbounded | N)]} of a ros2msg schema."""
    root = name.replace("/msg/", "/")
    types, current = {root: []}, root
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("MSG: "):
            current = line[5:].strip().replace("/msg/", "/")
            types[current] = []
            continue
        if not line or line.startswith("==="):
            continue
        words = line.split()
        if len(words) < 2 or "=" in words[1] or (len(words) > 2 and words[2].startswith("=")):
            continue  # a constant
        ftype, field = words[0], words[1]
        array = None
        if ftype.endswith("]"):
            ftype, n = ftype[:-1].split("[")
            array = int(n) if n else -1
        types[current].append((field, ftype.replace("/msg/", "/"), array))
    return root, types


class CdrDecoder:
    def __init__(self, root, types):
        self.root, self.types = root, types

    def decode(self, data):
        self.buf, self.at = data, 4  # encapsulation header; offsets align from its end
        return self._struct(self.root)

    def _align(self, n):
        self.at += (-(self.at - 4)) % n

    def _value(self, ftype):
        if ftype == "string":
            self._align(4)
            n = struct.unpack_from("<I", self.buf, self.at)[0]
            s = self.buf[self.at + 4:self.at + 4 + n - 1].decode(errors="replace") if n else ""
            self.at += 4 + n
            return s
        fmt = PRIMITIVES.get(ftype)
        if fmt is None:
            return self._struct(ftype)
        size = struct.calcsize(fmt)
        self._align(size)
        v = struct.unpack_from("<" + fmt, self.buf, self.at)[0]
        self.at += size
        return v

    def _array(self, ftype, n):
        fmt = PRIMITIVES.get(ftype)
        if fmt is not None and ftype != "bool":
            size = struct.calcsize(fmt)
            if n:
                self._align(size)
            a = np.frombuffer(self.buf, dtype=np.dtype("<" + fmt), count=n, offset=self.at)
            self.at += n * size
            return a
        return [self._value(ftype) for _ in range(n)]

    def _struct(self, name):
        out = {}
        for field, ftype, array in self.types[name]:
            if array is None:
                out[field] = self._value(ftype)
                continue
            if array < 0:
                self._align(4)
                array = struct.unpack_from("<I", self.buf, self.at)[0]
                self.at += 4
            out[field] = self._array(ftype, array)
        return out


def _file_records(path):
    with open(path, "rb") as f:
        buf = f.read()
    if buf[:8] != MAGIC:
        raise ValueError("%s: not an MCAP file" % path)
    for op, body in _records(memoryview(buf)[8:]):
        if op == OP_FOOTER:
            return
        if op != OP_CHUNK:
            yield op, body
            continue
        c = _Cursor(body)
        _, _, size, _ = c.take("QQQI")
        compression = c.string()
        data = bytes(c.blob("Q"))
        if compression == "zstd":
            data = zstd_decompress(data, size)
        elif compression:
            raise ValueError("%s: chunk compression '%s'" % (path, compression))
        yield from _records(memoryview(data))


def messages(paths, topics=None):
    """(topic, log_time_s, decoded message) of every message in the files, in file order."""
    for path in paths:
        schemas, channels = {}, {}
        for op, body in _file_records(path):
            c = _Cursor(body)
            if op == OP_SCHEMA:
                sid = c.take("H")
                name, encoding = c.string(), c.string()
                schemas[sid] = (name, encoding, bytes(c.blob("I")).decode())
            elif op == OP_CHANNEL:
                cid, sid = c.take("HH")
                topic, encoding = c.string(), c.string()
                name, schema_encoding, text = schemas[sid]
                if encoding == "cdr" and schema_encoding == "ros2msg":
                    channels[cid] = (topic, CdrDecoder(*parse_schema(name, text)))
            elif op == OP_MESSAGE:
                cid, _, log_ns, _ = c.take("HIQQ")
                if cid not in channels:
                    continue
                topic, decoder = channels[cid]
                if topics is None or topic in topics:
                    yield topic, log_ns * 1e-9, decoder.decode(bytes(body[c.at:]))
