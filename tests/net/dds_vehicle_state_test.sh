#!/usr/bin/env bash
# rt/keel/vehicle_state against keel run: keel-listen --topic vehicle_state --count 100
# prints 100 samples whose depth, heading, speed and position match the run's own-ship
# truth at each sample's t_sample_ns. The own ship here is the scripted track
# ([scripted_ownship], app/scripted_ownship.hpp: legs of constant speed and turn rate),
# recomputed in closed form below, so the comparison is with an analytic truth.
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 8
T=$(dds_tmp)

cat >"$T/run.toml" <<'EOF'
[kernel]
rate_hz = 50
[dis]
enabled = false
[scripted_ownship]
enabled = true
north_m = 100
east_m = -50
depth_m = 42
heading_deg = 10
[[scripted_ownship.leg]]
duration_s = 1.0
speed_mps = 4
[[scripted_ownship.leg]]
duration_s = 2.0
speed_mps = 6
turn_rate_dps = 5
EOF
dds_start "$KEEL_BIN/keel" run --config "$T/run.toml" --dds --no-realtime --quiet --duration 8 >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID
# 100 samples are 2 s of the 3 s cycle (1 s straight, then 2 s at 5 deg/s): whenever the
# listener joins, some lie in the turning leg. No sleep to get there (issue 15 item 22).
"$KEEL_BIN/keel-listen" --topic vehicle_state --count 100 --timeout 15 >"$T/vs.jsonl" 2>"$T/listen.err"
check "keel-listen --topic vehicle_state --count 100 exits 0 (rc=$?)" test $? -eq 0
check "100 JSON lines" test "$(wc -l <"$T/vs.jsonl")" -eq 100
if /usr/bin/python3 - "$T/vs.jsonl" <<'PY'
import json, math, sys
legs = [(1.0, 4.0, 0.0), (2.0, 6.0, math.radians(5))]
def truth(t):
    n, e, h = 100.0, -50.0, math.radians(10)
    cycle = sum(l[0] for l in legs)
    k, t = divmod(t, cycle)
    for _ in range(int(k)):
        for d, v, r in legs:
            n, e, h = step(n, e, h, d, v, r)
    for d, v, r in legs:
        if t < d:
            return step(n, e, h, t, v, r) + (v,)
        n, e, h = step(n, e, h, d, v, r)
        t -= d
def step(n, e, h, t, v, r):
    if r == 0:
        return n + v * t * math.cos(h), e + v * t * math.sin(h), h
    h1 = h + r * t
    return n + v / r * (math.sin(h1) - math.sin(h)), e - v / r * (math.cos(h1) - math.cos(h)), h1
rows = [json.loads(l) for l in open(sys.argv[1])]
worst = {"depth_m": 0, "heading_deg": 0, "speed_mps": 0, "pos_m": 0}
for r in rows:
    t = r["t_sample_ns"] * 1e-9
    n, e, h, v = truth(t)
    worst["depth_m"] = max(worst["depth_m"], abs(r["pos_ned_m"][2] - 42.0))
    dh = (math.degrees(r["heading_rad"] - h) + 180) % 360 - 180
    worst["heading_deg"] = max(worst["heading_deg"], abs(dh))
    worst["speed_mps"] = max(worst["speed_mps"], abs(r["speed_mps"] - v))
    worst["pos_m"] = max(worst["pos_m"], math.hypot(r["pos_ned_m"][0] - n, r["pos_ned_m"][1] - e))
ticks = [r["tick"] for r in rows]
print("# worst differences from the analytic track over %d samples: %s" % (len(rows), worst))
ok = worst["depth_m"] < 1e-6 and worst["heading_deg"] < 1e-3 and worst["speed_mps"] < 1e-6 and worst["pos_m"] < 1e-3
ok = ok and all(b > a for a, b in zip(ticks, ticks[1:]))
turning = sum(1 for r in rows if (r["t_sample_ns"] * 1e-9) % 3.0 > 1.0)
print("# %d of the samples in the turning leg; first: t=%.2f s n=%.3f e=%.3f heading=%.3f deg" % (
    turning, rows[0]["t_sample_ns"] * 1e-9, rows[0]["pos_ned_m"][0], rows[0]["pos_ned_m"][1], math.degrees(rows[0]["heading_rad"])))
ok = ok and turning > 0
sys.exit(0 if ok else 1)
PY
then ok "depth, heading, speed and position equal the run's own-ship truth at every sample's t_sample"
else not_ok "vehicle_state samples vs the run's own-ship truth"; head -1 "$T/vs.jsonl"; fi
wait "$kp"
if /usr/bin/python3 - "$T/run.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
v = s["dds"]["topics"]["vehicle_state"]
assert v["handed_off"] == s["ticks"], v
assert v["written"] + v["ring_dropped"] == v["handed_off"], v
assert s["allocs_after_freeze"] == 0, s
PY
then ok "one VehicleState per tick, each written or counted as dropped; allocs_after_freeze 0"
else not_ok "vehicle_state summary"; tail -1 "$T/run.json"; fi

# The real vehicle (dynamics, config/vehicles/ssn.toml) under way: the live run's DDS
# samples against the run's telemetry CSV. No inputs reach either run, so `keel batch`
# with the same configuration computes the very same trajectory on the simulated clock;
# its --out CSV row at each sample's t_sample is the run's telemetry for that instant.
cat >"$T/vehicle.toml" <<'EOF'
[kernel]
rate_hz = 50
[dis]
enabled = false
[vehicle.initial]
depth_m = 50
heading_deg = 45
speed_mps = 5
rpm = 150
EOF
dds_start "$KEEL_BIN/keel" run --config "$T/vehicle.toml" --dds --no-realtime --quiet --duration 8 >"$T/vrun.json" 2>"$T/vrun.err"
kp=$DDS_PID
"$KEEL_BIN/keel-listen" --topic vehicle_state --count 20 --timeout 15 >"$T/vv.jsonl" 2>/dev/null
check "keel-listen --topic vehicle_state --count 20 against keel run with the SSN (rc=$?)" test $? -eq 0
wait "$kp"
"$KEEL_BIN/keel" batch --config "$T/vehicle.toml" --duration 8 --out "$T/batch.csv" --quiet >/dev/null 2>"$T/batch.err"
check "keel batch --out writes the telemetry CSV (rc=$?)" test $? -eq 0
if /usr/bin/python3 - "$T/vv.jsonl" "$T/batch.csv" <<'PY'
import csv, json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
tel = {round(float(r["t_s"]) * 1000): r for r in csv.DictReader(open(sys.argv[2]))}
worst = {"depth_m": 0.0, "heading_deg": 0.0, "speed_mps": 0.0, "north_east_m": 0.0}
missing = 0
for r in rows:
    c = tel.get(round(r["t_sample_ns"] / 1e6))
    if c is None:
        missing += 1
        continue
    worst["depth_m"] = max(worst["depth_m"], abs(r["pos_ned_m"][2] - float(c["depth_m"])))
    dh = (math.degrees(r["heading_rad"]) - float(c["heading_deg"]) + 180) % 360 - 180
    worst["heading_deg"] = max(worst["heading_deg"], abs(dh))
    worst["speed_mps"] = max(worst["speed_mps"], abs(r["speed_mps"] - float(c["speed_mps"])))
    worst["north_east_m"] = max(worst["north_east_m"], math.hypot(r["pos_ned_m"][0] - float(c["north_m"]),
                                                                  r["pos_ned_m"][1] - float(c["east_m"])))
span = (rows[0]["speed_mps"], rows[-1]["speed_mps"])
print("# %d samples (t %.2f..%.2f s, speed %.4f..%.4f m/s); worst |DDS - CSV|: %s; missing rows %d" % (
    len(rows), rows[0]["t_sample_ns"] * 1e-9, rows[-1]["t_sample_ns"] * 1e-9, span[0], span[1], worst, missing))
# The CSV prints 6 decimals: agreement to its rounding.
ok = missing == 0 and worst["depth_m"] < 2e-6 and worst["heading_deg"] < 2e-6 and worst["speed_mps"] < 2e-6 \
    and worst["north_east_m"] < 3e-6 and span[0] != span[1]
sys.exit(0 if ok else 1)
PY
then ok "SSN under way: depth, heading, speed and position of every DDS sample equal the telemetry CSV row at its t_sample"
else not_ok "vehicle_state vs telemetry CSV"; head -3 "$T/batch.csv"; head -1 "$T/vv.jsonl"; fi
check "allocs_after_freeze 0 with the vehicle and DDS attached" /usr/bin/python3 -c '
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1]); sys.exit(s["allocs_after_freeze"] != 0)' "$T/vrun.json"
