#!/usr/bin/env bash
# The ROS 2 .msg files (net/idl/keel_msgs/msg/*.msg) correspond exactly to the IDL types
# (net/idl/*.idl): same structs, same field names in the same order, same types and fixed
# array sizes, same constants. This is what lets a ROS 2 node on rmw_cyclonedds read
# Keel's topics: the wire layout (XCDR1, final) follows from these declarations.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
msgs=("$root"/net/idl/keel_msgs/msg/*.msg)
plan $((1 + 2 * ${#msgs[@]}))  # one per struct and one per constants set, plus the file set
tap_run /usr/bin/python3 - "$root" <<'PY'
import glob, os, re, sys
root = sys.argv[1]
idl_to_ros = {"boolean": "bool", "double": "float64", "float": "float32", "octet": "byte",
              "char": "char", "int8": "int8", "uint8": "uint8", "int16": "int16",
              "uint16": "uint16", "int32": "int32", "uint32": "uint32", "int64": "int64",
              "uint64": "uint64", "long": "int32", "short": "int16"}
fails = 0
def report(ok, what):
    global fails
    print(("ok - " if ok else "not ok - ") + what)
    fails += 0 if ok else 1

structs, consts = {}, {}
for path in sorted(glob.glob(os.path.join(root, "net/idl/*.idl"))):
    text = open(path).read()
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"^#.*$", "", text, flags=re.M)
    for m in re.finditer(r"module\s+(\w+)_Constants\s*\{(.*?)\};", text, re.S):
        for c in re.finditer(r"const\s+(\w+)\s+(\w+)\s*=\s*([^;]+);", m.group(2)):
            consts.setdefault(m.group(1), []).append((idl_to_ros[c.group(1)], c.group(2), c.group(3).strip()))
    for m in re.finditer(r"struct\s+(\w+)_\s*\{(.*?)\};", text, re.S):
        fields = []
        for f in re.finditer(r"(?:@key\s+)?([\w:]+)\s+(\w+)\s*((?:\[\d+\])*)\s*;", m.group(2)):
            t, name, dims = f.group(1), f.group(2), re.findall(r"\d+", f.group(3))
            if "::" in t:
                t = t.split("::")[-1].rstrip("_")
            else:
                t = idl_to_ros.get(t, "?" + t)
            if len(dims) > 1:
                report(False, f"{m.group(1)}.{name}: multi-dimensional arrays have no .msg form")
            fields.append((t + (f"[{dims[0]}]" if dims else ""), name))
        structs[m.group(1)] = fields

msgs = {}
for path in sorted(glob.glob(os.path.join(root, "net/idl/keel_msgs/msg/*.msg"))):
    name = os.path.basename(path)[:-4]
    fields, cs = [], []
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"([\w/]+(?:\[\d+\])?)\s+(\w+)\s*=\s*(\S+)", line)
        if m:
            cs.append((m.group(1), m.group(2), m.group(3)))
            continue
        m = re.fullmatch(r"([\w/]+(?:\[\d+\])?)\s+(\w+)", line)
        if not m:
            report(False, f"{name}.msg: cannot parse '{line}'")
            continue
        fields.append((m.group(1), m.group(2)))
    msgs[name] = (fields, cs)

report(set(structs) == set(msgs), f"one .msg per IDL struct: idl {sorted(structs)} msg {sorted(msgs)}")
for name in sorted(set(structs) & set(msgs)):
    want, (got, cs) = structs[name], msgs[name]
    diffs = [f"  {i}: idl {w} msg {g}" for i, (w, g) in enumerate(zip(want, got)) if w != g]
    if len(want) != len(got):
        diffs.append(f"  idl has {len(want)} fields, msg {len(got)}")
    report(not diffs, f"{name}.msg matches keel_msgs::msg::dds_::{name}_ ({len(want)} fields)")
    for d in diffs:
        print("#" + d)
    report(sorted(cs) == sorted(consts.get(name, [])), f"{name}.msg constants match {name}_Constants")
sys.exit(1 if fails else 0)
PY
