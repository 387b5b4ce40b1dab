# Shared by the fault tests (issue 16 item 11; sourced, not a test itself). Each fault test
# runs `keel run` live on the real clock, injects one fault while it runs, and asserts:
# the kernel keeps its deadline (every tick of --duration run, overruns and lateness within
# wide bounds: the machine is shared), the right alarm is raised while it runs, and the
# input log replays to the same state hash after every tick (keel replay: nothing the
# model saw before, at or after the fault is lost or different).
#   fault_enter_netns "$@" [SETUP]  first thing: re-exec in a private network namespace
#                          (loopback up; SETUP runs inside, as root of the namespace)
#   fault_config FILE [TOML...]     a run configuration: 50 Hz, SCHED_FIFO 50 (where
#                          permitted; no memory locking), DDS master state and health at 10 Hz, DIS off unless
#                          the extra TOML lines (appended) have their own [dis] section
#   fault_start NAME CMD...         start a background process (killed at exit); pid in FAULT_PID
#   wait_for SECONDS CMD...         poll CMD every 0.1 s until it succeeds (0) or time is up (1)
#   lines_at_least FILE N           true when FILE has at least N lines (for wait_for)
#   json_lines_match FILE PYEXPR    true when a JSON line of FILE (keel-listen) satisfies
#                          PYEXPR over `m` (samples only; disposal lines skipped)
#   judge_deadline SUMMARY TICKS [MAX_SKIPPED] [MAX_LATE_MS]
#                          TAP checks (3): all TICKS ticks ran (sim_time = TICKS / 50 s); no
#                          allocation after freeze; overruns <= max(5, 2 % of the ticks),
#                          skipped slots <= MAX_SKIPPED (default 2) and max lateness < MAX_LATE_MS
#                          (default 250 ms): wide bounds for a shared machine
#   judge_replay LOG SUMMARY        TAP check (1): keel replay LOG reproduces the run's state
#                          hash, not diverged, not partial, with the same tick count
set -uo pipefail
: "${KEEL_BIN:?run through make test (KEEL_BIN)}"
: "${KEEL_ROOT:=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$KEEL_ROOT/config/cyclonedds-loopback.xml}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
FAULT_PY=/usr/bin/python3

fault_enter_netns() {  # fault_enter_netns SETUP "$@"
  local setup=$1 u
  shift
  if [[ -z ${KEEL_FAULT_NETNS:-} ]]; then
    export KEEL_FAULT_NETNS=1 KEEL_FAULT_SETUP=$setup
    for u in "unshare -n" "unshare -rn"; do
      if $u sh -c 'ip link set lo up' 2>/dev/null; then
        rm -rf "$FAULT_TMP"  # the re-executed script makes its own
        exec $u bash -c 'ip link set lo up && eval "$KEEL_FAULT_SETUP" && exec bash "$0" "$@"' "$0" "$@"
      fi
    done
    skip_all "no private network namespace here (unshare -n / -rn): the fault test needs one"
  fi
  echo "# in a private network namespace"
}

FAULT_PIDS=()
FAULT_TMP=$(mktemp -d /tmp/keel-fault.XXXXXX)
fault_cleanup() {
  local p
  for p in "${FAULT_PIDS[@]}"; do kill -CONT "$p" 2>/dev/null; kill "$p" 2>/dev/null; done
  for p in "${FAULT_PIDS[@]}"; do wait "$p" 2>/dev/null; done
  [[ -n ${KEEL_KEEP_TMP:-} ]] || rm -rf "$FAULT_TMP"
}
at_exit fault_cleanup

fault_start() {  # fault_start NAME CMD...: stdout NAME.out, stderr NAME.err in FAULT_TMP
  local name=$1
  shift
  "$@" >"$FAULT_TMP/$name.out" 2>"$FAULT_TMP/$name.err" &
  FAULT_PID=$!
  FAULT_PIDS+=("$FAULT_PID")
}

fault_config() {
  local f=$1 l dis=1
  shift
  for l in "$@"; do [[ $l == "[dis]" ]] && dis=0; done
  cat >"$f" <<'TOML'
[kernel]
rate_hz = 50
[realtime]
lock_memory = false     # RSS is not what these tests look at
fifo_priority = 50      # the deadline is asserted as deployed: SCHED_FIFO where permitted
[dds]
master_state_hz = 10
health_hz = 10
TOML
  ((dis)) && printf '[dis]\nenabled = false\n' >>"$f"
  for l in "$@"; do echo "$l" >>"$f"; done
}

wait_for() {
  local secs=$1 i
  shift
  for ((i = 0; i < secs * 10; i++)); do
    "$@" && return 0
    sleep 0.1
  done
  return 1
}

lines_at_least() { [[ -f $1 ]] && (($(wc -l <"$1") >= $2)); }

json_lines_match() {
  $FAULT_PY - "$1" "$2" <<'PY'
import json, sys
try:
    lines = open(sys.argv[1]).read().splitlines()
except OSError:
    sys.exit(1)
for l in lines:
    try:
        m = json.loads(l)
    except ValueError:
        continue
    if m.get("disposed"):
        continue
    try:
        if eval(sys.argv[2], {"m": m}):
            sys.exit(0)
    except Exception:  # noqa: BLE001
        pass
sys.exit(1)
PY
}

judge_deadline() {
  tap_run $FAULT_PY - "$1" "$2" "${3:-2}" "${4:-250}" <<'PY'
import json, sys
path, ticks, max_skipped, max_late_ms = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
def ok(c, what):
    print(("ok - " if c else "not ok - ") + what)
try:
    s = json.loads(open(path).read().strip().splitlines()[-1])
except Exception as e:  # noqa: BLE001
    s = {}
    print("# no summary in %s: %r" % (path, e))
ok(s.get("ticks") == ticks and abs(s.get("sim_time_s", -1) - ticks / 50.0) < 1e-9,
   "deadline: all %d ticks ran, %.1f s simulated (%s ticks, %s s)" % (ticks, ticks / 50.0, s.get("ticks"), s.get("sim_time_s")))
ok(s.get("allocs_after_freeze") == 0 and s.get("frees_after_freeze") == 0,
   "no allocation after freeze through the fault (%s allocs, %s frees)" % (s.get("allocs_after_freeze"), s.get("frees_after_freeze")))
over, skipped, late = s.get("overruns", 1 << 60), s.get("skipped_slots", 1 << 60), s.get("max_lateness_us", 1 << 60)
ok(over <= max(5, ticks // 50) and skipped <= max_skipped and late < max_late_ms * 1000,
   "deadline within wide bounds: overruns %s <= %d, skipped slots %s <= %d, max lateness %s us < %d ms (mean %s us; fifo %s)" %
   (over, max(5, ticks // 50), skipped, max_skipped, late, max_late_ms, s.get("mean_lateness_us"), s.get("realtime", {}).get("fifo")))
PY
}

judge_replay() {
  local log=$1 summary=$2
  "$KEEL_BIN/keel" replay --quiet "$log" >"$FAULT_TMP/replay.json" 2>"$FAULT_TMP/replay.err"
  local rc=$?
  tap_run $FAULT_PY - "$FAULT_TMP/replay.json" "$summary" "$rc" <<'PY'
import json, sys
def last(p):
    try:
        return json.loads(open(p).read().strip().splitlines()[-1])
    except Exception:  # noqa: BLE001
        return {}
r, s, rc = last(sys.argv[1]), last(sys.argv[2]), int(sys.argv[3])
good = (rc == 0 and r.get("state_hash") is not None and r.get("state_hash") == s.get("state_hash") and
        r.get("ticks") == s.get("ticks") and not r.get("replay_diverged") and not r.get("replay_partial"))
print(("ok - " if good else "not ok - ") +
      "the input log replays tick for tick to the run's state hash through the fault "
      "(rc %d, %s ticks, hash %s vs %s, diverged %s, partial %s)" %
      (rc, r.get("ticks"), r.get("state_hash"), s.get("state_hash"), r.get("replay_diverged"), r.get("replay_partial")))
PY
}
