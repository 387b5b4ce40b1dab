#!/usr/bin/env bash
# keel-console (the ncurses console emulator) run in tmux against keel run over the
# cannelloni backend on the loopback, driven with tmux send-keys and read with
# capture-pane: it takes the helm, orders rudder, and shows the boat's heading change.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 6
. "$here/can_lib.sh"
command -v tmux >/dev/null || bail "tmux (make deps installs it)"
tmp=$(mktemp -d /tmp/keel-tmux.XXXXXX)
sock=$tmp/tmux.sock
session=keelconsole$$
keel_pid=
cleanup() {
  tmux -S "$sock" kill-server 2>/dev/null
  [[ -n $keel_pid ]] && kill "$keel_pid" 2>/dev/null
  rm -rf "$tmp"
}
at_exit cleanup
screen() { tmux -S "$sock" capture-pane -p -t "$session"; }
# Waits (bounded) until the screen matches REGEX.
wait_screen() {
  local re=$1 i
  for ((i = 0; i < 200; i++)); do
    screen | grep -qE "$re" && return 0
    sleep 0.1
  done
  return 1
}
# The actual course the helm panel shows ("Course   <ordered> deg   <actual> deg").
course() { screen | sed -nE 's/^\| Course +[-0-9.]+ deg +([-0-9.]+) deg.*/\1/p' | head -1; }

cfg=$(can_test_config "$tmp")
"$KEEL_BIN/keel" keygen "$tmp/keys.toml" --station 3:helm-console >/dev/null
pk=$(free_udp_port)
pc=$(free_udp_port)
while [[ $pc == "$pk" ]]; do pc=$(free_udp_port); done
"$KEEL_BIN/keel" run --config "$cfg" --no-realtime --quiet --duration 60 --crew-keys "$tmp/keys.toml" \
  --can "cannelloni:127.0.0.1:$pc:$pk" >"$tmp/summary.json" 2>"$tmp/keel.err" &
keel_pid=$!
tmux -S "$sock" new-session -d -s "$session" -x 160 -y 30 \
  "$KEEL_BIN/keel-console --can cannelloni:127.0.0.1:$pk:$pc --station 3 --role helm --key-file $tmp/keys.toml --counter-file $tmp/counter; sleep 30"
if wait_screen 'master state: [0-9]+ frames, live'; then
  ok "keel-console shows the master state arriving over cannelloni"
else
  nok "keel-console shows the master state arriving: $(screen | head -3)"
fi
tmux -S "$sock" send-keys -t "$session" c
if wait_screen 'HELM: you \(station 3\)'; then
  ok "pressing c in the helm panel takes the helm (the master state names station 3)"
else
  nok "the helm was taken: $(screen | sed -n 2p)"
fi
c0=$(course)
for ((i = 0; i < 20; i++)); do tmux -S "$sock" send-keys -t "$session" Right; done
if wait_screen 'Rudder +\+20\.0 deg'; then
  ok "20 presses of Right order rudder +20 deg"
else
  nok "rudder +20 ordered: $(screen | grep Rudder)"
fi
if wait_screen 'actual +\+1[0-9]\.[0-9]\)|actual +\+20\.0\)'; then
  ok "the actual rudder angle follows on the panel ($(screen | grep -m1 'Rudder'))"
else
  nok "actual rudder shown: $(screen | grep -m1 Rudder)"
fi
turned=0
for ((i = 0; i < 150; i++)); do
  c1=$(course)
  if [[ -n $c0 && -n $c1 ]] && /usr/bin/python3 -c "import sys; sys.exit(0 if (($c1 - $c0 + 540) % 360 - 180) >= 1.0 else 1)"; then
    turned=1
    break
  fi
  sleep 0.1
done
if ((turned)); then
  ok "the panel shows the boat's heading change to starboard ($c0 -> $c1 deg)"
else
  nok "heading change shown: course $c0 -> $(course)"
fi
screen >"$tmp/screen.txt"
tmux -S "$sock" send-keys -t "$session" q
sleep 0.3
kill "$keel_pid" 2>/dev/null
wait "$keel_pid" 2>/dev/null
keel_pid=
if grep -q '"rejected":{}' "$tmp/summary.json"; then
  ok "Keel refused none of the console's frames"
else
  nok "Keel refused some of the console's frames: $(tail -1 "$tmp/summary.json" | head -c 300)"
fi
