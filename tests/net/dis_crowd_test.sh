#!/usr/bin/env bash
# Issue 16 item 12 (scale): 10,000 remote entities dead-reckoned inside the 50 Hz budget with
# the whole kernel attached. tests/net/dis_crowd.py sends 10,000 moving entities (an Entity
# State each every 5 s: 2,000 PDUs a second) to a live `keel run` at 50 Hz with the SSN, crew,
# sensors and weapons: every tick decodes its PDUs and the sensors look at every contact.
# Checks: all 10,000 listed; nothing dropped in the rx ring; the kernel's CPU per tick (mean and
# worst, sampled CPU time: unaffected by other load) is inside the 20 ms budget with headroom;
# no allocation after freeze.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 5  # 1 shell check, 4 from the summary block
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-crowd.XXXXXX)
at_exit 'rm -rf "$tmp"'
read -r p_keel p_peer < <($py "$here/free_ports.py" 2)
cat >"$tmp/crowd.toml" <<CONF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[dds]
enabled = false
[dis]
exercise = 9
entity = 5
address = "127.0.0.1:$p_peer"
listen = "127.0.0.1:$p_keel"
remote_capacity = 10000
CONF
"$keel" run --config "$tmp/crowd.toml" --duration 14 --quiet >"$tmp/sum.json" 2>"$tmp/err" &
pk=$!
$py "$here/dis_crowd.py" --to "$p_keel" --entities 10000 --seconds 13 >"$tmp/sent" 2>"$tmp/perr" &
pp=$!
wait $pp
wait $pk
rc=$?
check "keel run with a 10,000-entity crowd exits 0 (rc $rc $(head -c 200 "$tmp/err" | tr '\n' ' ') $(head -c 200 "$tmp/perr" | tr '\n' ' '))" \
  test $rc -eq 0
tap_run $py - "$tmp/sum.json" "$(cat "$tmp/sent" 2>/dev/null || echo 0)" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
sent = int(sys.argv[2])
tr = s["dis"]["transport"]
def ok(c, what):
    print(("ok - " if c else "not ok - ") + what)
ok(s["dis_remote_entities"] == 10000,
   "all 10,000 entities are in the table (%d; %d PDUs sent, %d updates)" % (s["dis_remote_entities"], sent, s["dis"]["entity_updates"]))
ok(tr["rx_ring_drops"] == 0 and tr["rx_socket_drops"] == 0,
   "nothing dropped on the way in (ring %d, socket %d, %d datagrams)" % (tr["rx_ring_drops"], tr["rx_socket_drops"], tr["rx_datagrams"]))
# CPU time, sampled (issue 16 item 2): other processes on the host do not inflate it.
mean, worst = s["mean_tick_cpu_us"], s["max_tick_cpu_us"]
ok(mean < 5000 and worst < 20000,
   "the kernel's CPU per tick is inside the 20 ms budget: mean %.0f us, worst %.0f us (%d ticks, %d overruns, worst lateness %.1f ms)"
   % (mean, worst, s["ticks"], s["overruns"], s["max_lateness_us"] / 1000.0))
ok(s["allocs_after_freeze"] == 0, "no allocation after freeze (%d)" % s["allocs_after_freeze"])
PY
exit $((fails > 0))
