#!/usr/bin/env bash
# Fault: a stalled tick (issue 16 item 11). `keel run` (50 Hz, DDS on) is stopped with
# SIGSTOP for about 0.6 s in mid-run and continued: the kernel thread wakes 30 grid slots
# late. Asserted: the stall is counted (overruns, skipped slots matching the stall's
# length), the kernel recovers its schedule (at most the catch-up ticks run late, then
# the grid again; no tick lost from the simulated time), the deadline alarm is raised
# (master state ALARM_DEADLINE_MISSED on DDS after the stall, never before it; an ALARM
# line on stderr), and the input log replays to the same state hash.
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns true "$@"
plan 10
T=$FAULT_TMP
fault_config "$T/keel.toml"
fault_start master "$KEEL_BIN/keel-listen" --topic master_state --timeout 40
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 12 --log "$T/run.log"
kp=$FAULT_PID
# The stall comes once DDS has matched and the master state flows (discovery takes seconds).
wait_for 30 json_lines_match "$T/master.out" '"alarms" in m' ||
  bail "no master state sample on DDS within 30 s: $(tail -3 "$T/keel.err")"
# A second of samples before the stall (10 Hz), to show the alarm was not on before it.
wait_for 20 lines_at_least "$T/master.out" 10 || bail "fewer than 10 master state samples in 20 s"
kill -0 "$kp" 2>/dev/null || bail "keel run ended before the stall: $(tail -3 "$T/keel.err")"
before=$(wc -l <"$T/master.out")
t0=$(date +%s%N)
kill -STOP "$kp"
sleep 0.6  # the stall itself (the fault), not a synchronisation
kill -CONT "$kp"
stall_ms=$((($(date +%s%N) - t0) / 1000000))
echo "# stopped for $stall_ms ms ($((stall_ms / 20)) grid slots)"
wait "$kp"
rc=$?
check "keel run ends normally after the stall (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 600 $((stall_ms / 20 + 10)) $((stall_ms + 250))
tap_run $FAULT_PY - "$T/keel.out" "$stall_ms" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
stall_slots = int(sys.argv[2]) // 20
def ok(c, what):
    print(("ok - " if c else "not ok - ") + what)
over, skipped = s["overruns"], s["skipped_slots"]
# Catch-up policy (docs/decisions/001-overrun-policy.md): the late tick and at most
# max_catchup_ticks (3) more run back to back, then the missed slots are skipped.
ok(over >= 1 and stall_slots - 8 <= skipped <= stall_slots + 10,
   "the stall is counted: %d overrun(s), %d grid slots skipped for a %d-slot stall" % (over, skipped, stall_slots))
# Buckets "<Nus" (1-2-5 upper bounds; empty ones omitted) and ">=500000us": 50 ms or more
# late are the buckets above "<50000us".
very_late = sum(b["ticks"] for b in s["lateness_histogram"]
                if b["bucket"].startswith(">=") or int(b["bucket"][1:-2]) > 50000)
ok(very_late <= 4 + 4,
   "the kernel recovers its schedule: %d tick(s) started 50 ms or more late (the late tick and its 3 catch-up ticks, "
   "plus slack for the machine's load)" % very_late)
PY
check "stderr says ALARM: deadline missed" grep -q "ALARM: deadline missed" "$T/keel.err"
grep -m1 "ALARM" "$T/keel.err" | sed 's/^/# /'
kill "${FAULT_PIDS[0]}" 2>/dev/null
wait "${FAULT_PIDS[0]}" 2>/dev/null
tap_run $FAULT_PY - "$T/master.out" "$before" <<'PY'
import json, sys
ms = [m for m in (json.loads(l) for l in open(sys.argv[1]) if l.strip()) if "alarms" in m]
n = int(sys.argv[2])
DEADLINE = 256
pre, post = ms[:max(0, n - 1)], ms[n:]
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
ok(any(m["alarms"] & DEADLINE for m in post) and not any(m["alarms"] & DEADLINE for m in pre),
   "master state: ALARM_DEADLINE_MISSED (256) after the stall (%d of %d samples), in none of the %d before it" %
   (sum(1 for m in post if m["alarms"] & DEADLINE), len(post), len(pre)))
ok(bool(post) and not post[-1]["alarms"] & DEADLINE,
   "master state: the deadline alarm clears again once the kernel is back on its grid (alarm_hold_s)")
PY
judge_replay "$T/run.log" "$T/keel.out"
