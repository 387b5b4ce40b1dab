#!/usr/bin/env bash
# A full disk under `keel run --log` (issue 15 item 5). The log goes to a 4 MiB tmpfs
# mounted in a private user+mount namespace (no root, nothing on the host changes); once
# keel runs, a filler file takes the rest of it. Then, while keel still runs:
#  - the status line/stderr says ALARM at once (not only at exit);
#  - the health topic carries log_write_failed and a growing log_dropped_records;
#  - the master state carries the ALARM_LOG_WRITE_FAILED bit (32);
# and at the end the run kept its deadline (all its ticks, exit 4 = I/O failed while
# running, with the summary), log_dropped_records > 0, and the log replays as partial.
set -uo pipefail
: "${KEEL_BIN:?run through make test (KEEL_BIN)}"
: "${KEEL_ROOT:=$(cd "$(dirname "$0")/../.." && pwd)}"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$KEEL_ROOT/config/cyclonedds-loopback.xml}
. "$(dirname "$0")/../lib/tap.sh"
py=/usr/bin/python3
if [[ -z ${KEEL_FULLDISK_NS:-} ]]; then
  export KEEL_FULLDISK_NS=1
  for u in "unshare -mn" "unshare -rmn"; do
    if $u sh -c 'ip link set lo up && mount -t tmpfs -o size=64k none /mnt' 2>/dev/null; then
      exec $u bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
    fi
  done
  skip_all "no user+mount namespace here (unshare -rmn): cannot mount a small tmpfs"
fi
plan 11
echo "# in a private network and mount namespace"
T=$(mktemp -d /tmp/keel-full-disk.XXXXXX)
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  umount "$T/disk" 2>/dev/null
  rm -rf "$T"
}
at_exit cleanup
mkdir "$T/disk"
mount -t tmpfs -o size=4m none "$T/disk" || bail "mount a 4 MiB tmpfs"
cat >"$T/keel.toml" <<'CONF'
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[dis]
enabled = false
[dds]
health_hz = 5
master_state_hz = 5
CONF
"$KEEL_BIN/keel-listen" --topic health --timeout 18 >"$T/health.jsonl" 2>/dev/null &
pids+=($!)
"$KEEL_BIN/keel-listen" --topic master_state --timeout 18 >"$T/master.jsonl" 2>/dev/null &
pids+=($!)
"$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 12 --log "$T/disk/run.log" \
  >"$T/run.json" 2>"$T/run.err" &
kr=$!
pids+=($kr)
for _ in $(seq 100); do grep -q "dds on domain" "$T/run.err" 2>/dev/null && [[ -s $T/disk/run.log ]] && break; sleep 0.1; done
# Both listeners have a sample from before the disk fills (DDS discovery can take seconds), and
# health has reported a tick past 0: the tick reached before the fill is then known (under load
# the first sample seen can be tick 0's, and the replay check below needs a tick > 0).
health_tick() {
  $py -c 'import json,sys; print(max([json.loads(l).get("tick", 0) for l in open(sys.argv[1]) if l.strip()] or [0]))' \
    "$T/health.jsonl" 2>/dev/null || echo 0
}
for _ in $(seq 150); do
  [[ -s $T/health.jsonl && -s $T/master.jsonl ]] && (($(health_tick) > 0)) && break
  sleep 0.1
done
check "health and master state arrive before the disk fills" test -s "$T/health.jsonl" -a -s "$T/master.jsonl"
# Fill the disk while keel runs; the tick reached just before it (health), for the replay.
tick_before=$(health_tick)
dd if=/dev/zero of="$T/disk/fill" bs=64k 2>/dev/null
alarm_while_running=no
for _ in $(seq 100); do
  if grep -q "ALARM: input log write failed" "$T/run.err"; then
    kill -0 "$kr" 2>/dev/null && alarm_while_running=yes
    break
  fi
  sleep 0.1
done
check "keel says ALARM (input log write failed) while still running" test "$alarm_while_running" = yes
grep "ALARM" "$T/run.err" | head -1 | sed 's/^/# /'
wait "$kr"
rc=$?
check "the run ends with exit 4 (I/O failed while running) (rc $rc)" test $rc -eq 4
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
pids=()
tap_run $py - "$T" <<'PY'
import json, sys
T = sys.argv[1]
def ok(c, what):
    print(('ok - ' if c else 'not ok - ') + what)
try:
    s = json.loads(open(T + '/run.json').read().strip().splitlines()[-1])
except Exception as e:  # noqa: BLE001
    s = {}
    print('# no summary: %r' % e)
ok(s.get('log_write_failed') is True and s.get('log_dropped_records', 0) > 0,
   'summary: log_write_failed, log_dropped_records %s > 0' % s.get('log_dropped_records'))
ok(s.get("ticks") == 600 and abs(s.get("sim_time_s", 0) - 12.0) < 1e-9,
   'the run kept its deadline: all 600 ticks, 12 s simulated (%s, %s)' % (s.get('ticks'), s.get('sim_time_s')))
# Wide bounds (a shared machine, no SCHED_FIFO here): the failing disk never stalls the kernel.
ok(s.get("overruns", 1 << 60) <= 12 and s.get("skipped_slots", 1 << 60) <= 2 and s.get("max_lateness_us", 1 << 60) < 250000,
   'the failing disk never stalled the kernel: overruns %s <= 12, skipped slots %s <= 2, max lateness %s us < 250 ms' %
   (s.get('overruns'), s.get('skipped_slots'), s.get('max_lateness_us')))
ok('log_write_failed' in s.get('crew', {}).get('alarms', []), 'summary crew alarms include log_write_failed')
health = [json.loads(l) for l in open(T + '/health.jsonl') if l.strip()]
bad = [h for h in health if h.get('log_write_failed')]
ok(bad and bad[-1]['log_dropped_records'] > bad[0]['log_dropped_records'] and
   any(not h.get('log_write_failed') for h in health),
   'health: log_write_failed raised during the run (%d of %d samples), drops growing %s -> %s' %
   (len(bad), len(health), bad and bad[0]['log_dropped_records'], bad and bad[-1]['log_dropped_records']))
ms = [m for m in (json.loads(l) for l in open(T + '/master.jsonl') if l.strip()) if 'alarms' in m]  # samples, not disposals
ok(any(m['alarms'] & 32 for m in ms) and any(not m['alarms'] & 32 for m in ms),
   'master state: ALARM_LOG_WRITE_FAILED (32) set once the disk filled (%d of %d samples)' %
   (sum(1 for m in ms if m['alarms'] & 32), len(ms)))
PY
rm -f "$T/disk/fill"
"$KEEL_BIN/keel" replay "$T/disk/run.log" --quiet >"$T/replay.json" 2>"$T/replay.err"
rc=$?
got=$($py -c "import json,sys; d=json.loads(open(sys.argv[1]).read().strip().splitlines()[-1]); print(d['replay_partial'], d['replay_diverged'])" "$T/replay.json" 2>/dev/null)
check "the log written up to the full disk replays, partial, not diverged (rc $rc: $got)" test $rc -eq 0 -a "$got" = "True False"
replayed=$($py -c "import json,sys; print(json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])['ticks'])" "$T/replay.json" 2>/dev/null)
check "nothing logged before the disk filled is lost: the replay covers $replayed ticks >= the $tick_before reached before" \
  test "${replayed:-0}" -ge "${tick_before:-999999}" -a "${tick_before:-0}" -gt 0
