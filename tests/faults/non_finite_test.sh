#!/usr/bin/env bash
# Fault: a non-finite value injected into the dynamics (issue 16 item 11). A scenario played
# live (`keel run --scenario`, 50 Hz, DDS on) has [[faults]] inject = "non_finite_state" at
# 4 s: the vehicle writes a NaN into the body velocity before that tick's step (kFault v1
# type 2, logged like every input). Asserted: the step's guard catches it once
# (vehicle.non_finite_state counted, the refusal event on stderr), the boat is held with a
# finite state (vehicle_state on DDS: ALARM_FAULT from then on, never before, every number
# finite; the summary's vehicle finite), the DIS own entity never sent a non-finite sample,
# the kernel keeps its deadline, and the input log replays the injection to the same hash.
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns true "$@"
plan 11
T=$FAULT_TMP
port=$($FAULT_PY -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
fault_config "$T/keel.toml" "[dis]" "enabled = true" "address = \"127.0.0.1:$port\""
cat >"$T/nan.toml" <<TOML
description = "A NaN injected into the own ship's dynamics at 4 s"
vehicle = "$KEEL_ROOT/config/vehicles/ssn.toml"
duration_s = 10
rate_hz = 50
[initial]
depth_m = 50
speed_mps = 5
rpm = 100
[[faults]]
t_s = 4
inject = "non_finite_state"
TOML
check "keel check-config accepts the fault" "$KEEL_BIN/keel" check-config "$T/nan.toml"
fault_start vs "$KEEL_BIN/keel-listen" --topic vehicle_state --timeout 40
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --scenario "$T/nan.toml" --log "$T/run.log"
kp=$FAULT_PID
wait "$kp"
rc=$?
check "keel run ends normally after the fault (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 500
check "stderr names the refusal (vehicle.non_finite_state)" grep -q "vehicle.non_finite_state" "$T/keel.err"
grep -m1 "non_finite" "$T/keel.err" | sed 's/^/# /'
kill "${FAULT_PIDS[0]}" 2>/dev/null
wait "${FAULT_PIDS[0]}" 2>/dev/null
tap_run $FAULT_PY - "$T/keel.out" "$T/vs.out" <<'PY'
import json, math, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
def numbers(x):
    if isinstance(x, dict):
        for v in x.values(): yield from numbers(v)
    elif isinstance(x, list):
        for v in x: yield from numbers(v)
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        yield float(x)
v = s.get("vehicle", {})
ok(s.get("rejected", {}).get("vehicle.non_finite_state") == 1 and all(math.isfinite(n) for n in numbers(v)) and bool(v),
   "caught once (vehicle.non_finite_state %s), the summary's vehicle all finite" % s.get("rejected", {}).get("vehicle.non_finite_state"))
ok(s.get("dis", {}).get("own_invalid_samples") == 0 and s.get("dis", {}).get("es_sent", 0) >= 1,
   "DIS: no non-finite own-ship sample reached the Entity State encoder (%s invalid, %s sent)" %
   (s.get("dis", {}).get("own_invalid_samples"), s.get("dis", {}).get("es_sent")))
raw = [l for l in open(sys.argv[2]) if l.strip()]
vs = []
for l in raw:
    try:
        m = json.loads(l)  # Python reads NaN and Infinity too: they would fail the check below
    except ValueError:
        continue
    if "alarms" in m:
        vs.append(m)
FAULT = 1
pre = [m for m in vs if m["t_sample_ns"] < 4_000_000_000]
post = [m for m in vs if m["t_sample_ns"] > 4_100_000_000]
ok(pre and post and not any(m["alarms"] & FAULT for m in pre) and all(m["alarms"] & FAULT for m in post),
   "vehicle_state: ALARM_FAULT in all %d samples after 4 s, in none of the %d before" % (len(post), len(pre)))
bad = sum(1 for m in vs for n in numbers(m) if not math.isfinite(n))
held = post and len({json.dumps(m.get("pos_ned_m")) for m in post}) == 1
ok(vs and bad == 0 and held,
   "vehicle_state: every number finite in all %d samples (%d not), the position held after the fault (%s)" %
   (len(vs), bad, post and post[-1].get("pos_ned_m")))
PY
judge_replay "$T/run.log" "$T/keel.out"
