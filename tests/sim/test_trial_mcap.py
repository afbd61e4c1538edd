#!/usr/bin/env python3
"""The demo's MCAP pictures (app/sim/trial_mcap.py) and their reader
(app/sim/mcap_read.py) on a real recording: `ramp replay` of the shared
VLP-32C capture with --record (zstd chunks, every output topic). The reader
must decode every channel, the Grid's cells must equal the TerrainGrid's of
the same map (elevation and slope, NaN alike), and trial_mcap.py must write
both PNGs (checked by their magic bytes); a recording without the bench's
ground truth still draws.
  test_trial_mcap.py RAMP_BINARY SOURCE_DIR SHARED_DIR
Exit 77 (skipped) without matplotlib or the shared capture."""
import os
import re
import subprocess
import sys
import tempfile

try:
    import matplotlib  # noqa: F401
    import numpy as np
except ImportError as e:
    print("skipped: %s (apt-get install python3-matplotlib)" % e)
    sys.exit(77)


def fail(msg):
    sys.exit("FAIL: " + msg)


def record_replay(ramp, src, shared, d):
    lidar = os.path.join(shared, "data", "lidar")
    pcap = os.path.join(lidar, "nebula_vlp32_from_db3.pcap")
    if not os.path.exists(pcap):
        print("skipped: %s absent (the shared captures are not checked out)" % pcap)
        sys.exit(77)
    with open(os.path.join(src, "config", "sim.yaml")) as f:
        config = f.read()
    config = config.replace("  domain_id: 0", "  domain_id: %d" % (130 + os.getpid() % 50))
    config = re.sub(r"  (scan|rollouts)_rate_hz: [\d.]+", r"  \1_rate_hz: 2.0", config)
    with open(os.path.join(d, "sim.yaml"), "w") as f:
        f.write(config)
    subprocess.run([ramp, "replay", "--config", os.path.join(d, "sim.yaml"), "--pcap", pcap,
                    "--sensor", "vlp32c", "--calib",
                    os.path.join(lidar, "ref", "calib", "cal_nebula_VLP32.yaml"), "--goal", "20,0",
                    "--status-period-s", "0", "--record", os.path.join(d, "ramp.mcap")],
                   check=True, capture_output=True, timeout=120)


def check_grid(last):
    grid, terrain = last.get("/ramp/terrain_grid"), last.get("/ramp/terrain")
    if grid is None or terrain is None:
        fail("no /ramp/terrain_grid or /ramp/terrain message decoded")
    import trial_mcap
    if grid["column_count"] != terrain["info"]["width"]:
        fail("Grid columns %d, terrain width %d" % (grid["column_count"], terrain["info"]["width"]))
    for field, layer in (("elevation_m", "elevation_m"), ("slope_rad", "slope_rad")):
        cells = trial_mcap.grid_layer(grid, field).ravel()
        if not np.array_equal(cells, np.asarray(terrain[layer]), equal_nan=True):
            fail("the Grid's %s differs from the TerrainGrid's" % field)
    if not np.isfinite(cells).any():
        fail("the Grid has no known cell")


def check_magic(path, magic):
    with open(path, "rb") as f:
        if f.read(len(magic)) != magic:
            fail("%s is not a PNG" % path)
    print("ok: %s (%d bytes)" % (path, os.path.getsize(path)))


def main():
    ramp, src, shared = sys.argv[1:4]
    sim = os.path.join(src, "app", "sim")
    sys.path.insert(0, sim)
    import mcap_read
    with tempfile.TemporaryDirectory() as d:
        record_replay(ramp, src, shared, d)
        last = {}
        for topic, _, m in mcap_read.messages([os.path.join(d, "ramp.mcap")]):
            last[topic] = m
        for topic in ("/ramp/map", "/ramp/status", "/diagnostics", "/ramp/scan", "/ramp/cmd"):
            if topic not in last:
                fail("no %s message decoded (decoded: %s)" % (topic, sorted(last)))
        check_grid(last)
        subprocess.run([sys.executable, os.path.join(sim, "trial_mcap.py"), d], check=True)
        check_magic(os.path.join(d, "trial.png"), b"\x89PNG\r\n\x1a\n")
        check_magic(os.path.join(d, "timeline.png"), b"\x89PNG\r\n\x1a\n")
    print("PASS: every channel decoded, the Grid equals the terrain, both pictures drawn")


if __name__ == "__main__":
    main()
