#!/usr/bin/env bash
# Fault: CAN bus-off and recovery (issue 16 item 11). SocketCAN exists only in the VM of
# tools/vm/ (the host kernel has no CAN), so on the host this script re-runs itself there.
# Inside: `keel run` (50 Hz, SCHED_FIFO, no consoles, no DDS: the VM has no room for its buffers) on vcan0 with restart_ms = 2000, and
# candump -L -e recording the bus. vcan has no error counters and cannot go bus-off by
# itself, so the controller's error frames are injected the way a CAN driver reports them
# (linux/can/error.h, CAN_ERR_FLAG, delivered to every socket subscribed to error frames,
# Keel's included): TX warning (TEC 96), TX passive (TEC 128), bus-off, and once Keel is
# sending again, CAN_ERR_RESTARTED (what the kernel emits when restart-ms restarts the
# controller). Asserted, from candump's capture (decoded by canmatrix), Keel's --can-log,
# the summary and the input log:
#  - Keel's bus-off path ran: its transmissions pause on bus-off, it asks for a restart
#    after restart_ms and probes (vcan refuses the netlink restart), the port recovers;
#  - the bus-off alarm: MsCrew bus_state 3 (bus-off) to the consoles after the fault,
#    0 (active) before it and again after the restart, and in the summary;
#  - the kernel keeps its deadline (every tick ran, no allocation; VM-wide bounds);
#  - nothing already logged is lost: the four error frames are in Keel's candump log,
#    every frame Keel logged as sent is on the bus in order, and the input log replays to
#    the run's state hash with the bus-off seen again.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
inner=14  # checks printed inside the VM

if [[ -z ${KEEL_IN_VM:-} ]]; then  # --- host side ------------------------------------------
  . "$root/tests/lib/tap.sh"
  plan $((1 + inner))
  vmerr=$(mktemp)
  at_exit 'rm -f "$vmerr"'
  tap_run "$root/tools/vm/run.sh" --timeout "${KEEL_VM_TIMEOUT:-300}" --env KEEL_TAP_NESTED=1 "$0" 2>"$vmerr"
  rc=$?
  cat "$vmerr" >&2
  if grep -q '^# keel-vm: guest ready after' "$vmerr" && ((rc != 124 && rc != 125 && rc != 2)); then
    ok "the VM booted and ran the bus-off fault test (exit $rc)"
  else
    nok "the VM booted and ran the bus-off fault test (tools/vm/run.sh exit $rc)"
  fi
  exit "$rc"
fi

# --- inside the VM (root, vcan0 up) -----------------------------------------------------------
. "$root/tests/faults/fault_lib.sh"
. "$root/tests/panels_can/can_lib.sh"
plan "$inner"
T=$FAULT_TMP
restart_ms=2000
ticks=800  # 16 s at 50 Hz
fault_config "$T/keel.toml" "[can]" "master_period_ms = 100" "restart_ms = $restart_ms" \
  "[vehicle.initial]" "depth_m = 50.0" "speed_mps = 5.0" "rpm = 100.0"

# Every exec costs 0.2-0.5 s under TCG (the binary comes over 9p), so the waits here use bash
# builtins only (fault_lib's wait_for runs sleep and its command 10 times a second).
exec {nap_fd}<> <(:)
nap() { read -r -t "$1" -u "$nap_fd" || true; }
vm_wait() {  # vm_wait SECONDS CMD...: CMD (a function) every 50 ms until it succeeds or time is up
  local deadline=$((SECONDS + $1))
  shift
  while ((SECONDS < deadline)); do
    "$@" && return 0
    nap 0.05
  done
  return 1
}
receivers() {  # CAN_RAW receivers registered on vcan0
  local line n=0
  while IFS= read -r line; do [[ $line =~ ^\ *vcan0\  ]] && n=$((n + 1)); done </proc/net/can/rcvlist_all
  echo "$n"
}
more_receivers() { (($(receivers) > before)); }
keel_bus_open() { [[ -s $T/keel.err && $(<"$T/keel.err") == *"keel: can on"* ]]; }

# candump of every data and error frame, registered before Keel starts.
before=$(receivers)
fault_start candump candump -L "vcan0,0:0,#FFFFFFFF"  # all data frames and every error class
dump_pid=$FAULT_PID
vm_wait 30 more_receivers || bail "candump did not register on vcan0"

fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --no-dds --duration $((ticks / 50)) --can socketcan:vcan0 \
  --can-log "$T/keel.canlog" --log "$T/run.log"
kp=$FAULT_PID
vm_wait 60 keel_bus_open || bail "keel's CAN bus did not open: $(tail -3 "$T/keel.err")"

# The injector: one raw AF_CAN socket (no CAN library). It waits for Keel's frames, injects
# the controller's way into bus-off, waits for Keel to send again (after its restart_ms
# pause) and then injects the restart. Every wait is on frames seen, bounded by a timeout.
$FAULT_PY - vcan0 "$T/inject.txt" >"$T/inject.out" 2>&1 <<'PY'
import socket, struct, sys, time
ERR = 0x20000000  # CAN_ERR_FLAG
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.bind((sys.argv[1],))
s.settimeout(30)
log = open(sys.argv[2], "w")
def keel_frames(n, only=None):  # waits for n of Keel's frames (only: with this id)
    while n > 0:
        can_id = struct.unpack("=I", s.recv(16)[:4])[0]
        if can_id & ERR:
            raise SystemExit("unexpected error frame on the injector's socket")
        n -= only is None or can_id == only
def error_frame(cls, ctrl=0, tec=0, rec=0, what=""):
    data = bytes([0, ctrl, 0, 0, 0, 0, tec, rec])
    s.send(struct.pack("=IB3x8s", ERR | cls | 0x200, 8, data))  # 0x200: CAN_ERR_CNT, counters in data[6..7]
    log.write("%.6f %s\n" % (time.time(), what))
keel_frames(30)                                        # Keel is up and sending (~1 s of master state)
error_frame(0x004, ctrl=0x08, tec=96, what="warning")  # CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING
error_frame(0x004, ctrl=0x20, tec=128, what="passive") # CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE
error_frame(0x040, tec=255, what="bus-off")            # CAN_ERR_BUSOFF
keel_frames(30, 0x506)                                 # Keel sends again (after restart_ms): its
                                                       # queue, then 1 s of live MsCrew frames
error_frame(0x100, what="restarted")                   # CAN_ERR_RESTARTED
keel_frames(10, 0x506)                                 # and goes on
print("injected: warning, passive, bus-off, restarted")
PY
check "the injector put vcan0 through warning, passive, bus-off and restarted ($(tail -1 "$T/inject.out"))" \
  grep -q '^injected:' "$T/inject.out"
wait "$kp"
rc=$?
check "keel run ends normally (rc $rc)" test "$rc" -eq 0
kill "$dump_pid" 2>/dev/null
wait "$dump_pid" 2>/dev/null

# Deadline: every tick ran, nothing allocated; overruns, skipped slots and lateness within
# VM-wide bounds (TCG on a shared host: fault_lib's judge_deadline bounds are for the host).
tap_run $FAULT_PY - "$T/keel.out" "$ticks" <<'PY'
import json, sys
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
ticks = int(sys.argv[2])
try:
    s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
except Exception as e:  # noqa: BLE001
    s = {}
    print("# no summary: %r" % e)
ok(s.get("ticks") == ticks and abs(s.get("sim_time_s", -1) - ticks / 50.0) < 1e-9 and
   s.get("allocs_after_freeze") == 0 and s.get("frees_after_freeze") == 0,
   "deadline: all %d ticks ran through the bus-off (%s ticks, %s s), no allocation after freeze (%s allocs, %s frees)" %
   (ticks, s.get("ticks"), s.get("sim_time_s"), s.get("allocs_after_freeze"), s.get("frees_after_freeze")))
over, skipped, late = s.get("overruns", 1 << 60), s.get("skipped_slots", 1 << 60), s.get("max_lateness_us", 1 << 60)
# A kernel blocked by the bus (a send waiting on a controller that is off) shows as seconds of
# lateness (restart_ms is 2 s); overruns and skipped slots come from the host descheduling the VM.
ok(over <= ticks // 2 and skipped <= ticks // 10 and late < 1_000_000,
   "deadline within VM bounds: overruns %s <= %d, skipped slots %s <= %d, max lateness %s us < 1 s "
   "(max tick %s us, max tick CPU %s us; fifo %s)" %
   (over, ticks // 2, skipped, ticks // 10, late, s.get("max_tick_us"), s.get("max_tick_cpu_us"),
    s.get("realtime", {}).get("fifo")))
PY

# The summary: the bus-off seen by the port and by the consoles' decoder, and recovered.
eval "$(json_vars "$T/keel.out" S events='d["can"]["bus_off_events"]' errors='d["can"]["error_frames"]' \
  shown='d["can"]["bus_state"]' port_off='d["can"]["bus"]["bus_off"]' restarts='d["can"]["bus"]["restarts"]' \
  port_state='d["can"]["bus"]["state"]' rx_err='d["can"]["bus"]["rx_error_frames"]' \
  tx_err='d["can"]["bus"]["tx_errors"]' ring='d["can"]["bus"]["tx_ring_dropped"]' \
  replaced='d["can"]["bus"]["tx_replaced"]' dropped='d["can"]["bus"]["tx_dropped"]' log_lines='d["can"]["bus"]["log_lines"]' \
  hash='d["state_hash"]')"
check "summary: one bus-off event from 4 error frames, bus active again (events $S_events, error frames $S_errors, state $S_shown)" \
  test "$S_events" = 1 -a "$S_errors" = 4 -a "$S_shown" = active
check "the port went bus-off once and recovered (bus_off $S_port_off, restarts $S_restarts, state $S_port_state, rx error frames $S_rx_err)" \
  test "$S_port_off" = 1 -a "$S_restarts" -ge 1 -a "$S_port_state" = active -a "$S_rx_err" = 4
check "no frame lost to a send error or a full ring through the bus-off (tx_errors $S_tx_err, tx_ring_dropped $S_ring; queue policy: $S_replaced replaced, $S_dropped dropped)" \
  test "$S_tx_err" = 0 -a "$S_ring" = 0

can_decode "$T/candump.out" >"$T/dump.jsonl"
tap_run $FAULT_PY - "$T/candump.out" "$T/dump.jsonl" "$T/keel.canlog" "$restart_ms" "$S_log_lines" <<'PY'
import json, sys
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
ERR = 0x20000000
def frames(path):
    out = []
    for l in open(path):
        p = l.split()
        if len(p) >= 3 and "#" in p[2]:
            out.append((float(p[0].strip("()")), int(p[2].split("#")[0], 16), p[2]))
    return out
dump, restart_s = frames(sys.argv[1]), int(sys.argv[4]) / 1000.0
errs = [(t, i & 0x1FF) for t, i, _ in dump if i & ERR]
keel = [t for t, i, _ in dump if not i & ERR]  # the only data frames on vcan0 are Keel's
classes = [c & ~0x200 for _, c in errs]
t_off = next((t for t, c in errs if c & 0x040), None)
t_rst = next((t for t, c in errs if c & 0x100), None)
ok(classes == [0x004, 0x004, 0x040, 0x100] and t_off is not None and t_rst is not None,
   "candump recorded the injected error frames: %s" % " ".join("0x%03x" % c for c in classes))
if t_off is None or t_rst is None:
    t_off = t_rst = 0.0
# Keel's own bus-off handling: it stops sending on bus-off (0.5 s allowed for its I/O thread
# to see the error frame), asks for a restart after restart_ms and probes: sending resumes.
before = [t for t in keel if t_off - 1.0 <= t < t_off]
paused = [t for t in keel if t_off + 0.5 <= t < t_off + restart_s - 0.2]
after = [t for t in keel if t >= t_off + restart_s - 0.2]
resumed = after[0] - t_off if after else -1
ok(len(before) >= 10 and not paused and after and resumed < restart_s + 5.0,
   "Keel's sending paused on bus-off and resumed after restart_ms = %d ms: %d frames in the second before, "
   "%d in [+0.5 s, +%.1f s], first again at +%.2f s" % (restart_s * 1000, len(before), len(paused), restart_s - 0.2, resumed))
crew = [(f["t"], int(f["signals"]["bus_state"])) for f in map(json.loads, open(sys.argv[2])) if f["name"] == "MsCrew"]
t_first = errs[0][0] if errs else 0.0  # the TX warning: the first injected error frame
pre = [b for t, b in crew if t < t_first]
seq = [(t, b) for t, b in crew if t >= t_first]
# Between the warning and the bus-off Keel may still send (the injector's frames are ms
# apart under TCG), and what it queued while paused goes out first, in order: frames made
# before the kernel thread saw the bus-off may show active (0), warning (1) or passive (2).
# Then the alarm (3) holds until the restart, and clears (0) for good.
k3 = next((k for k, (_, b) in enumerate(seq) if b == 3), len(seq))
k0 = next((k for k in range(k3, len(seq)) if seq[k][1] != 3), len(seq))
ok(pre and all(b == 0 for b in pre) and all(b in (0, 1, 2) for _, b in seq[:k3]) and k0 - k3 >= 5,
   "the bus-off alarm is raised to the consoles: MsCrew bus_state 0 in %d frames before the fault (%s), then %d "
   "frames in %s, then 3 (bus-off) in %d frames" % (len(pre), sorted(set(pre)), k3, sorted({b for _, b in seq[:k3]}), k0 - k3))
tail = [b for _, b in seq[k0:]]
ok(len(tail) >= 5 and all(b == 0 for b in tail) and seq[k0][0] > t_rst,
   "the alarm clears on recovery: MsCrew bus_state 0 in all %d frames after the bus-off ones, the first %.2f s after "
   "CAN_ERR_RESTARTED" % (len(tail), seq[k0][0] - t_rst if k0 < len(seq) else -1))
# Keel's candump log: every line counted, the four error frames it received, and every
# frame it logged as sent is on the bus, in order (candump's capture).
lines = open(sys.argv[3]).read().splitlines()
klog = frames(sys.argv[3])
kerr = [i & 0x1FF & ~0x200 for _, i, _ in klog if i & ERR]
ksent = [f for _, i, f in klog if not i & ERR]
dsent = [f for _, i, f in dump if not i & ERR]
ok(kerr == [0x004, 0x004, 0x040, 0x100] and str(len(lines)) == sys.argv[5] and ksent == dsent and len(ksent) > 100,
   "Keel's --can-log lost nothing: %d lines (log_lines %s), the 4 error frames, and the %d frames it sent equal "
   "candump's %d, in order" % (len(lines), sys.argv[5], len(ksent), len(dsent)))
PY

judge_replay "$T/run.log" "$T/keel.out"
eval "$(json_vars "$FAULT_TMP/replay.json" R events='d["can"]["bus_off_events"]' errors='d["can"]["error_frames"]')"
check "the replay sees the same bus-off from the logged error frames (events $R_events, error frames $R_errors)" \
  test "$R_events" = 1 -a "$R_errors" = 4
