#!/usr/bin/env bash
# keel-render frame time at 1024x768, headless on Mesa (llvmpipe: LIBGL_ALWAYS_SOFTWARE=1),
# against a floor measured in the same run: frames that only clear the same framebuffer and
# finish. Periscope view at periscope depth, sea state 4 (the carpet's heights from the wave
# model every frame), chase and plan views. Target: >= 20 fps for the periscope view.
# Writes $KEEL_BUILD/bench/render_fps.json ({"render_fps": {value, unit, floor, ratio, target,
# loadavg, note}}, the format of build/bench/results.json) and prints a table.
set -euo pipefail
: "${KEEL_BIN:?run through make bench}"
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
out=${KEEL_BUILD:-$root/build}/bench
mkdir -p "$out"
export LIBGL_ALWAYS_SOFTWARE=1
R="$KEEL_BIN/keel-render"
frames=${KEEL_RENDER_BENCH_FRAMES:-60}
floor=$("$R" --frames "$frames" --floor)
scope=$("$R" --frames "$frames" --view periscope --sea-state 4)
chase=$("$R" --frames "$frames" --view chase --sea-state 4)
plan=$("$R" --frames "$frames" --view plan --sea-state 4)
/usr/bin/python3 - "$out/render_fps.json" "$floor" "$scope" "$chase" "$plan" <<'PY'
import json, os, sys
path, floor, scope, chase, plan = sys.argv[1], *(json.loads(a) for a in sys.argv[2:])
load = [float(x) for x in open("/proc/loadavg").read().split()[:3]]
print(f"{'case':34s} {'fps':>8s} {'ms/frame':>9s} {'x floor':>8s} {'cpu ms':>8s} {'triangles':>10s}  (triangles drawn)")
for name, r in (("floor (clear + finish)", floor), ("periscope, sea state 4", scope), ("chase, sea state 4", chase),
                ("plan", plan)):
    print(f"{name:34s} {r['fps']:8.1f} {1000 / r['fps']:9.2f} {floor['fps'] / r['fps']:8.2f} "
          f"{r['cpu_ms_per_frame']:8.1f} {r['triangles']:10d}")
print(f"renderer: {scope['renderer']}, {scope['width']}x{scope['height']}, load {load}")
def view(r):
    return {"fps": round(r["fps"], 2), "cpu_ms_per_frame": round(r["cpu_ms_per_frame"], 2), "triangles": r["triangles"]}
rec = {"render_fps": {"value": round(scope["fps"], 3),
                      "unit": f"frames/s (1024x768, periscope, sea state 4, {scope['triangles']:,} triangles)",
                      "floor": {"name": "clear-and-finish frames of the same framebuffer (same run)",
                                "value": round(floor["fps"], 3)},
                      "ratio": round(floor["fps"] / scope["fps"], 3), "target": ">= 20",
                      "loadavg": load,
                      "cpu_ms_per_frame": round(scope["cpu_ms_per_frame"], 2),
                      "triangles": scope["triangles"],
                      "views": {"periscope": view(scope), "chase": view(chase), "plan": view(plan)},
                      "note": f"{scope['triangles']} triangles drawn; {scope['cpu_ms_per_frame']:.1f} ms CPU a frame over all "
                              f"threads (wall fps falls with the load average, here {load[0]:.1f} on {os.cpu_count()} cores); "
                              f"chase {chase['fps']:.1f} fps ({chase['cpu_ms_per_frame']:.1f} ms CPU, {chase['triangles']} triangles), "
                              f"plan {plan['fps']:.1f} fps; {scope['renderer']}; ratio: floor fps / periscope fps"}}
json.dump(rec, open(path, "w"), indent=1)
print(f"wrote {path}")
PY
