#!/usr/bin/env bash
# rt/keel/sonar_waterfall against keel run (issue 11, Deliver 4: the passive sonar's
# bearing-time history on DDS for a display). A merchant crosses 1.6 km off a boat at rest
# (scenario contact, on DIS inside the run); the sensors file asks for a row every 0.25 s.
# keel-listen takes 30 rows; each row's loudest bin must be the bin of the merchant's true
# bearing at the row's t_sample_ns (from the scenario's geometry, straight course, constant
# speed), within one bin; the rows come at the configured rate (t_sample spacing on the
# interval's grid, and on the wall clock); every row handed off is written or counted; the
# kernel thread allocates nothing; and the run, waterfall and all, replays to its state hash.
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 9
T=$(dds_tmp)

interval=0.25
sed "s/^waterfall_interval = .*/waterfall_interval = { value = $interval, unit = \"s\", source = \"test: four rows a second\" }/" \
  "$KEEL_ROOT/config/sensors/sonar.toml" >"$T/sonar.toml"
cat >"$T/run.toml" <<EOF
[kernel]
rate_hz = 50
[sensors]
file = "$T/sonar.toml"
EOF
cat >"$T/scenario.toml" <<'EOF'
description = "sonar waterfall on DDS: a merchant crossing 1.6 km off a boat at rest"
vehicle = "config/vehicles/ssn.toml"
duration_s = 600
rate_hz = 50
[initial]
depth_m = 30.0
heading_deg = 0.0
speed_mps = 0.0
rpm = 0.0
[[contacts]]
marking = "MERCHANT"
entity_type = "1.3.0.17"
force_id = 3
north_m = 1500
east_m = -600
course_deg = 90
speed_kn = 15
EOF
grep -q "^waterfall_interval = { value = $interval" "$T/sonar.toml" || bail "cannot set waterfall_interval in the test's sonar file"

dds_start "$KEEL_BIN/keel" run --config "$T/run.toml" --scenario "$T/scenario.toml" --dds --no-realtime --quiet \
  --duration 14 --log "$T/run.log" >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID
# Each line stamped with its arrival (monotonic wall clock) as it comes out of keel-listen.
"$KEEL_BIN/keel-listen" --topic sonar_waterfall --count 30 --timeout 30 2>"$T/listen.err" |
  /usr/bin/python3 -u -c '
import sys, time
for line in sys.stdin:
    print("%.6f %s" % (time.monotonic(), line.rstrip("\n")), flush=True)' >"$T/wf.txt"
rc=${PIPESTATUS[0]}
check "keel-listen --topic sonar_waterfall --count 30 exits 0 (rc=$rc)" test "$rc" -eq 0
check "30 rows" test "$(wc -l <"$T/wf.txt")" -eq 30

tap_run /usr/bin/python3 - "$T/wf.txt" "$interval" <<'PY'
import json, math, sys
interval = float(sys.argv[2])
rows = []
for line in open(sys.argv[1]):
    stamp, js = line.split(" ", 1)
    r = json.loads(js)
    r["arrival_s"] = float(stamp)
    rows.append(r)
kn = 1852.0 / 3600.0
def true_bearing_deg(t_s):  # merchant: 1500 N, -600 E, course 090 at 15 kn; own ship at the origin, at rest
    n, e = 1500.0, -600.0 + 15 * kn * t_s
    return math.degrees(math.atan2(e, n)) % 360.0
def wrap180(d):
    return (d + 180.0) % 360.0 - 180.0
worst_bins, worst_deg, bad, table = 0.0, 0.0, 0, []
for r in rows:
    lv = r["level_db"]
    w = r["bin_width_deg"]
    peak = max(range(len(lv)), key=lambda b: lv[b])
    t = r["t_sample_ns"] * 1e-9
    tb = true_bearing_deg(t)
    err = wrap180((peak + 0.5) * w - tb)  # bin centre vs truth
    worst_deg = max(worst_deg, abs(err))
    if abs(err) > w:  # within a bin
        bad += 1
    opposite = lv[(peak + len(lv) // 2) % len(lv)]
    table.append((r["seq"], t, tb, peak, (peak + 0.5) * w, lv[peak], r["noise_db"], opposite))
print("# seq  t_sample_s  true_brg  peak_bin  bin_centre  peak_dB  noise_dB  opposite_dB")
for x in table[:4] + [None] + table[-4:]:
    print("#  ..." if x is None else "# %4d  %9.2f  %8.2f  %8d  %10.1f  %7.1f  %8.1f  %11.1f" % x)
ok = bad == 0 and len(rows) == 30 and all(len(r["level_db"]) == 180 and r["bin_width_deg"] == 2.0 for r in rows)
print(("ok" if ok else "not ok") + " - every row's loudest bin is the merchant's true-bearing bin within one bin "
      "(worst %.2f deg from the bin centre, %d rows off)" % (worst_deg, bad))
# The contact stands out and the far side is noise: the row is a bearing picture, not a constant.
ok = all(x[5] > x[6] + 20 and abs(x[7] - x[6]) < 6 for x in table)
print(("ok" if ok else "not ok") + " - the merchant's bin is > 20 dB above the row's noise, the opposite bearing within 6 dB of it")

seqs = [r["seq"] for r in rows]
ts = [r["t_sample_ns"] for r in rows]
dt = 20_000_000  # one tick at 50 Hz
iv = round(interval * 1e9)
gaps = [b - a for a, b in zip(ts, ts[1:])]
on_grid = all(t % iv < dt for s, t in zip(seqs, ts) if s > 1)  # row 1: the first tick
mean = (ts[-1] - ts[0]) / (len(ts) - 1) * 1e-9
conds = {"consecutive seq": seqs == list(range(seqs[0], seqs[0] + len(seqs))), "on the grid": on_grid,
         "each gap within a tick of the interval": all(iv - dt < g < iv + dt for g in gaps),
         "mean spacing the interval": abs(mean - interval) <= dt * 1e-9 / (len(ts) - 1),
         "interval_s field": all(abs(r["interval_s"] - interval) < 1e-6 for r in rows)}
ok = all(conds.values())
if not ok:
    print("# failed: %s; t_sample_ns %s" % ([k for k, v in conds.items() if not v], ts))
print("# simulated rate: %d consecutive rows, t_sample spacing %.3f..%.3f s, mean %.5f s (configured %.2f s: %.3f rows/s)" % (
    len(ts), min(gaps) * 1e-9, max(gaps) * 1e-9, mean, interval, 1 / mean))
print(("ok" if ok else "not ok") + " - rows are consecutive (seq) and on the interval's grid: t_sample every %.2f s within one tick" % interval)
# Wall clock: the rows that arrived live (after the transient-local history burst at match).
arr = [r["arrival_s"] for r in rows]
k = 0
while k + 1 < len(arr) and arr[k + 1] - arr[0] < 0.05:
    k += 1
live = arr[k:]
if len(live) >= 10:
    wall = (live[-1] - live[0]) / (len(live) - 1)
    print("# wall-clock rate: %d rows arrived live (%d in the history burst at match), one every %.3f s (%.2f rows/s)" % (
        len(live), k, wall, 1 / wall))
    ok = 0.5 * interval < wall < 2.0 * interval  # real clock under load: wide bounds
    print(("ok" if ok else "not ok") + " - rows arrive on the wall clock at the configured rate (one every %.3f s, configured %.2f s)" % (wall, interval))
else:
    print("not ok - too few rows arrived live to time them (%d)" % len(live))
PY

wait "$kp"
check "keel run exits 0" test $? -eq 0
tap_run /usr/bin/python3 - "$T/run.json" "$interval" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
w = s["dds"]["topics"]["sonar_waterfall"]
interval = float(sys.argv[2])
want = int(round(s["sim_time_s"] / interval))  # the first tick's row, then one per interval
ok = abs(w["handed_off"] - want) <= 1 and w["written"] + w["ring_dropped"] == w["handed_off"] and s["allocs_after_freeze"] == 0
print("# summary: %s over %.2f s simulated (expected ~%d rows); allocs_after_freeze %d" % (w, s["sim_time_s"], want, s["allocs_after_freeze"]))
print(("ok" if ok else "not ok") + " - one row per interval handed off, each written or counted as dropped; allocs_after_freeze 0")
PY
"$KEEL_BIN/keel" replay "$T/run.log" --quiet >"$T/replay.json" 2>"$T/replay.err"
rc=$?
live=$(/usr/bin/python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])["state_hash"])' "$T/run.json" 2>/dev/null)
rep=$(/usr/bin/python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])["state_hash"])' "$T/replay.json" 2>/dev/null)
check "keel replay (no DDS, no display) of the run gives its state hash ($live = $rep, rc=$rc)" test "$rc" -eq 0 -a -n "$live" -a "$live" = "$rep"
