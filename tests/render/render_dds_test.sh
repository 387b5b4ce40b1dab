#!/usr/bin/env bash
# keel-render beside keel run (DDS on loopback, in a private network namespace where the
# host allows): headless screenshots at successive simulated times follow the boat.
#  - a turn (the scripted own ship: 1 s straight, then 6 deg/s, an analytic heading): a
#    periscope renderer and a plan renderer watch the same kernel at once; each frame's
#    heading is the truth at its time, and the pictures change as the heading does
#  - a dive (the vehicle, pitched down at 6 m/s): depth grows shot by shot and the
#    undersea chase view darkens with it
source "$(dirname "$0")/../net/dds_lib.sh"
dds_enter_netns "$@"
plan 17  # 5 runs, 10 on the turn, 2 on the dive
T=$(dds_tmp)
R="$KEEL_BIN/keel-render"
export LIBGL_ALWAYS_SOFTWARE=1

cat >"$T/turn.toml" <<'EOF2'
[kernel]
rate_hz = 50
[dis]
enabled = false
[sea]
state = 4
seed = 9
wind_from_deg = 300.0
[scripted_ownship]
enabled = true
depth_m = 5
heading_deg = 0
[[scripted_ownship.leg]]
duration_s = 1.0
speed_mps = 3
[[scripted_ownship.leg]]
duration_s = 60.0
speed_mps = 3
turn_rate_dps = 6
EOF2
"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 2:ood-panel >/dev/null
dds_start "$KEEL_BIN/keel" run --config "$T/turn.toml" --crew-keys "$T/keys.toml" --dds --no-realtime --quiet \
  --duration 20 >"$T/turn.json" 2>"$T/turn.err"
kp=$DDS_PID
"$R" --config "$T/turn.toml" --view periscope --at 2,6,10 --screenshot "$T/turn.png" --timeout 60 >"$T/turn.jsonl" 2>"$T/r1.err" &
r1=$!
"$R" --config "$T/turn.toml" --view plan --plan-range 200 --at 2,6,10 --screenshot "$T/plan.png" --timeout 60 >"$T/plan.jsonl" 2>"$T/r2.err" &
r2=$!
# After the first periscope frame (t = 2 s, low power) the OOD orders high power over DDS;
# the renderer takes the zoom from the master state (its field narrows from 32 to 8 deg).
for _ in $(seq 300); do [[ -s $T/turn.jsonl ]] && break; sleep 0.1; done
"$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --station 2 --claim ood --role ood --set periscope_zoom=1 \
  --wait 10 >"$T/panel.out" 2>&1
rc=$?
check "keel-panel: the OOD's order of periscope_zoom high is acknowledged (rc $rc) $(head -c 200 "$T/panel.out")" test $rc -eq 0
wait $r1
check "periscope renderer: three screenshots at t = 2, 6, 10 s (rc=$?) $(head -c 200 "$T/r1.err")" test "$(wc -l <"$T/turn.jsonl")" -eq 3
wait $r2
check "plan renderer beside it: three screenshots (rc=$?) $(head -c 200 "$T/r2.err")" test "$(wc -l <"$T/plan.jsonl")" -eq 3
wait $kp
check "keel run ended by itself after 20 s" grep -q '"ticks":1000' "$T/turn.json"

cat >"$T/dive.toml" <<'EOF2'
[kernel]
rate_hz = 50
[dis]
enabled = false
[vehicle.initial]
depth_m = 20.0
pitch_deg = -12.0
speed_mps = 6.0
rpm = 118.0
EOF2
dds_start "$KEEL_BIN/keel" run --config "$T/dive.toml" --dds --no-realtime --quiet --duration 25 >"$T/dive.json" 2>"$T/dive.err"
"$R" --config "$T/dive.toml" --view chase --at 2,10,20 --screenshot "$T/dive.png" --timeout 60 >"$T/dive.jsonl" 2>"$T/r3.err"
check "chase renderer through the dive: three screenshots $(head -c 200 "$T/r3.err")" test "$(wc -l <"$T/dive.jsonl")" -eq 3

tap_run /usr/bin/python3 - "$T" <<'PY'
import json, math, sys
import numpy as np
from PIL import Image
t = sys.argv[1]
def tap(ok, what):
    print(("ok - " if ok else "not ok - ") + what)
def shots(name):
    try:
        return [json.loads(l) for l in open(f"{t}/{name}.jsonl")]
    except Exception:
        return []
turn, plan, dive = shots("turn"), shots("plan"), shots("dive")
if len(turn) == 3 and len(plan) == 3:
    for s, p in zip(turn, plan):
        truth = 0.0 if s["t_s"] <= 1 else 6.0 * (s["t_s"] - 1.0)
        tap(abs(s["heading_deg"] - truth) < 0.5 and abs(p["heading_deg"] - truth) < 0.5,
            f"t = {s['t_s']:.0f} s: both renderers draw heading {s['heading_deg']:.2f} / {p['heading_deg']:.2f} deg "
            f"(truth {truth:.1f}; interpolated on t_sample_ns)")
        tap(s["dds"]["vehicle"] > 0 and s["dds"]["master"] > 0, f"t = {s['t_s']:.0f} s: samples taken {s['dds']}")
    fov = [s["fov_v_deg"] for s in turn]
    tap(abs(fov[0] - 32.0) < 0.01 and abs(fov[2] - 8.0) < 0.01,
        f"periscope field from the master state's zoom: {fov[0]:.1f} deg at low power, {fov[2]:.1f} deg after high was ordered")
    ims = [np.asarray(Image.open(s["file"]).convert("RGB")).astype(float) for s in turn]
    for a, b, sa, sb in ((ims[0], ims[1], turn[0], turn[1]), (ims[1], ims[2], turn[1], turn[2])):
        d = np.abs(a - b).mean()
        tap(d > 1.0, f"periscope view changed between heading {sa['heading_deg']:.0f} and {sb['heading_deg']:.0f} (mean |diff| {d:.2f})")
    pims = [np.asarray(Image.open(s["file"]).convert("RGB")).astype(float) for s in plan]
    tap(np.abs(pims[0] - pims[2]).mean() > 0.05, "plan view changed as the boat turned (its symbol and track)")
else:
    tap(False, "turn screenshots missing")
if len(dive) == 3:
    depths = [s["depth_m"] for s in dive]
    tap(depths[0] < depths[1] < depths[2] and depths[2] - depths[0] > 10, f"the boat dives: depths {[round(d, 1) for d in depths]}")
    lum = [np.asarray(Image.open(s["file"]).convert("L")).astype(float)[40:].mean() for s in dive]
    tap(lum[0] > lum[1] > lum[2], f"the undersea view darkens with depth: mean {[round(v, 1) for v in lum]}")
else:
    tap(False, "dive screenshots missing")
PY
