// ROS 2 message definitions independent of ramp's C++: the common ones from
// @foxglove/rosmsg-msgs-common (ROS 2 Humble), and ramp_msgs and
// foxglove_msgs read from the IDL the binary was built from
// (app/dds/idl/ramp_msgs.idl, foxglove_msgs.idl: @final structs of
// primitives, strings, nested types and unbounded sequences).
"use strict";

const fs = require("fs");
const path = require("path");

const kIdlPrimitive = { boolean: "bool", octet: "uint8", double: "float64", float: "float32" };
function rosType(idl) {
  // ROS 2's time is a primitive to @foxglove/rosmsg (as in its common definitions).
  if (idl === "builtin_interfaces::msg::dds_::Time_") return { type: "time", isComplex: false };
  const nested = /^(\w+)::msg::dds_::(\w+)_$/.exec(idl);
  if (nested) return { type: `${nested[1]}/${nested[2]}`, isComplex: true };
  return { type: kIdlPrimitive[idl] ?? idl, isComplex: false };
}

function readIdl(file, defs) {
  const text = fs.readFileSync(file, "utf8").replace(/\/\/[^\n]*/g, "");
  const pkg = /module\s+(\w+)\s*\{\s*module\s+msg/.exec(text)[1];
  for (const [, name, body] of text.matchAll(/@final\s+struct\s+(\w+)_\s*\{([^}]*)\}/g)) {
    const definitions = [];
    for (const [, seq, scalar, field] of body.matchAll(/(?:sequence<\s*([\w:]+)\s*>|([\w:]+))\s+(\w+)\s*;/g)) {
      definitions.push({ name: field, ...rosType(seq ?? scalar), isArray: seq != undefined });
    }
    defs[`${pkg}/${name}`] = { name: `${pkg}/${name}`, definitions };
  }
}

// { "pkg/Name": {name, definitions} } for every type ramp uses.
function rosDefinitions(src) {
  const defs = { ...require("@foxglove/rosmsg-msgs-common").ros2humble };
  for (const pkg of ["ramp_msgs", "foxglove_msgs"]) readIdl(path.join(src, `app/dds/idl/${pkg}.idl`), defs);
  return defs;
}

// The root type first, then every type it reaches (what MessageReader wants).
function definitionOf(defs, root) {
  const out = [], seen = new Set();
  const visit = (name) => {
    if (seen.has(name)) return;
    const d = defs[name];
    if (d == undefined) throw new Error(`no definition of ${name}`);
    seen.add(name);
    out.push(d);
    for (const f of d.definitions) if (f.isComplex) visit(f.type);
  };
  visit(root);
  return out;
}

module.exports = { rosDefinitions, definitionOf };
