#!/usr/bin/env bash
# VM harness self-test (TAP). On the host it re-runs itself inside the VM (tools/vm/run.sh),
# where it proves real SocketCAN: Debian's kernel with the CAN modules, vcan0/vcan1 up,
# cansend -> candump on vcan0 (classic and FD), an AF_CAN raw socket opened by Python
# (send and receive, judged by candump/cansend), interface isolation, and that the repo and
# Keel's binaries are visible and the repo writable at the host's path.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
inner=12  # checks printed inside the VM

if [[ -z ${KEEL_IN_VM:-} ]]; then  # --- host side ------------------------------------------
  plan $((2 + inner))
  nonce=$$.$RANDOM
  marker=$root/build/vm/smoke-marker
  vmerr=$(mktemp)
  at_exit 'rm -f "$marker" "$vmerr"'
  rm -f "$marker"
  tap_run "$root/tools/vm/run.sh" --timeout "${KEEL_VM_TIMEOUT:-240}" --env "KEEL_SMOKE_NONCE=$nonce" \
    --env "KEEL_SMOKE_MARKER=$marker" --env KEEL_TAP_NESTED=1 "$0" 2>"$vmerr"
  rc=$?
  cat "$vmerr" >&2
  # Booted means the guest said so (run.sh's "guest ready" line) and its exit status came
  # back (run.sh's 124 is a timeout, 125 a VM that never reported, 2 a usage error).
  if grep -q '^# keel-vm: guest ready after' "$vmerr" && ((rc != 124 && rc != 125 && rc != 2)); then
    ok "VM booted and reported the script's exit status ($rc)"
  else
    nok "VM booted and reported the script's exit status (run.sh exit $rc, no guest-ready line: $(tail -n 3 "$vmerr" | tr '\n' ' '))"
  fi
  if [[ -f $marker && $(cat "$marker") == "$nonce" ]]; then
    ok "a file written inside the VM reached the host repo with the passed environment"
  else
    nok "marker $marker written inside the VM missing or wrong on the host ('$(cat "$marker" 2>/dev/null)' != '$nonce')"
  fi
  exit "$rc"
fi

# --- inside the VM ---------------------------------------------------------------------------
plan "$inner"
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'

uname_r=$(uname -r)
check "guest runs Debian's 6.1 kernel ($uname_r)" test "${uname_r#6.1.0-}" != "$uname_r"
check "AF_CAN is in the kernel (/proc/net/can/stats)" test -r /proc/net/can/stats
for dev in vcan0 vcan1; do
  info=$(ip -details link show dev "$dev" 2>&1)
  if grep -q 'vcan' <<<"$info" && grep -q ',UP' <<<"$info" && grep -q 'mtu 72' <<<"$info"; then
    ok "$dev is a vcan interface, up, CAN FD capable (mtu 72)"
  else
    nok "$dev is a vcan interface, up, CAN FD capable: $info"
  fi
done

# Every exec costs 0.2-0.5 s under TCG (the binary comes over 9p), so polling loops use bash
# builtins only: count DEV's receivers in /proc/net/can/rcvlist_all, nap with read -t.
exec {nap_fd}<> <(:)
nap() { read -r -t "$1" -u "$nap_fd" || true; }
receivers() {  # receivers DEV: how many CAN_RAW receivers DEV has
  local line n=0
  while IFS= read -r line; do
    [[ $line =~ ^\ *$1\  ]] && n=$((n + 1))
  done </proc/net/can/rcvlist_all
  echo "$n"
}
# Start candump and wait until its socket is registered on DEV (no fixed sleeps).
# Usage: start_candump OUT DEV [ARGS...]; sets dump_pid.
start_candump() {
  local out=$1 dev=$2 before deadline
  shift 2
  before=$(receivers "$dev")
  timeout 20 candump -L "$@" "$dev" >"$out" 2>&1 &
  dump_pid=$!
  deadline=$((SECONDS + 10))
  while ((SECONDS < deadline)) && kill -0 "$dump_pid" 2>/dev/null; do
    (($(receivers "$dev") > before)) && return 0
    nap 0.05
  done
  nok "candump on $dev registered a receiver in /proc/net/can/rcvlist_all ($(cat "$out"))"
  return 1
}

# 1. classic frame: cansend -> candump
start_candump "$tmp/d1" vcan0 -n 1
cansend vcan0 123#DEADBEEF
wait "$dump_pid"
if grep -qE '^\([0-9]+\.[0-9]{6}\) vcan0 123#DEADBEEF$' "$tmp/d1"; then
  ok "cansend vcan0 123#DEADBEEF received by candump -L vcan0: $(cat "$tmp/d1")"
else
  nok "candump -L vcan0 got: '$(cat "$tmp/d1")'"
fi

# 2. CAN FD frame (flags 1 = BRS), 12 bytes (DLC rounds it to 12)
start_candump "$tmp/d2" vcan0 -n 1
cansend vcan0 '18FF0102##1112233445566778899AABBCC'
wait "$dump_pid"
# candump prints the flags nibble: 1 = BRS as sent, 5 = BRS | CANFD_FDF (set by kernels >= 6.0)
if grep -qE '^\([0-9.]+\) vcan0 18FF0102##[15]112233445566778899AABBCC$' "$tmp/d2"; then
  ok "CAN FD extended frame round trip on vcan0: $(cat "$tmp/d2")"
else
  nok "CAN FD frame: candump got '$(cat "$tmp/d2")'"
fi

# 3. isolation: a frame on vcan1 must not appear on vcan0 (candump -T stops after 1.5 s quiet)
start_candump "$tmp/d3" vcan0 -T 1500
iso_pid=$dump_pid
start_candump "$tmp/d3b" vcan1 -n 1
cansend vcan1 321#0102
wait "$dump_pid"
wait "$iso_pid"
if [[ ! -s $tmp/d3 ]] && grep -q 'vcan1 321#0102' "$tmp/d3b"; then
  ok "a frame on vcan1 reaches vcan1's candump and not vcan0's"
else
  nok "isolation: vcan0 saw '$(cat "$tmp/d3")', vcan1 saw '$(cat "$tmp/d3b")'"
fi

# 4. AF_CAN raw socket from a program (Python's socket module, no CAN library):
#    it receives cansend's frame on vcan1 and sends one that candump judges.
start_candump "$tmp/d4" vcan1 -n 2
/usr/bin/python3 - "$tmp/py" >"$tmp/py.out" 2>&1 <<'PY' &
import socket, struct, sys
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.bind(("vcan1",))
s.settimeout(15)
open(sys.argv[1] + ".ready", "w").close()
frame = s.recv(16)
can_id, dlc = struct.unpack("=IB3x", frame[:8])
print(f"rx {can_id:03X} {frame[8:8 + dlc].hex().upper()}")
s.send(struct.pack("=IB3x8s", 0x7A5, 3, bytes([0xCA, 0xFE, 0x42])))
PY
py_pid=$!
deadline=$((SECONDS + 15))
while ((SECONDS < deadline)) && [[ ! -e $tmp/py.ready ]] && kill -0 "$py_pid" 2>/dev/null; do nap 0.05; done
cansend vcan1 2A0#C0FFEE
wait "$py_pid"
py_rc=$?
wait "$dump_pid"
if ((py_rc == 0)) && grep -qx 'rx 2A0 C0FFEE' "$tmp/py.out"; then
  ok "an AF_CAN raw socket (Python, no CAN library) received cansend's 2A0#C0FFEE"
else
  nok "AF_CAN raw socket: exit $py_rc, output '$(cat "$tmp/py.out")'"
fi
if grep -qE 'vcan1 7A5#CAFE42$' "$tmp/d4"; then
  ok "a frame sent on that AF_CAN socket is seen by candump: $(grep 7A5 "$tmp/d4")"
else
  nok "candump on vcan1 did not see 7A5#CAFE42: '$(cat "$tmp/d4")'"
fi

# 5. the repo at the host's path, Keel's build, a writable share
check "repo visible at the host's path ($root)" test -f "$root/DEVELOPERS.md"
if [[ -n ${KEEL_BIN:-} && -x ${KEEL_BIN}/keel ]]; then
  if "$KEEL_BIN/keel" --help >"$tmp/keel.out" 2>&1; then
    ok "Keel's binary runs inside the VM ($KEEL_BIN/keel --help)"
  else
    nok "$KEEL_BIN/keel --help failed: $(head -n 5 "$tmp/keel.out")"
  fi
else
  ok "Keel's binary runs inside the VM # SKIP KEEL_BIN not set or keel not built"
fi
if [[ -n ${KEEL_SMOKE_MARKER:-} ]]; then
  if echo "$KEEL_SMOKE_NONCE" >"$KEEL_SMOKE_MARKER"; then ok "wrote $KEEL_SMOKE_MARKER"; else nok "cannot write $KEEL_SMOKE_MARKER"; fi
fi

