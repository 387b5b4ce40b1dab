#!/usr/bin/env bash
# Acceptance: a flood of malformed datagrams is counted (by reason, or as an I/O drop) and
# changes nothing else: the own ship's Entity State decisions, the remote entity table and
# the allocation count are those of the same run without the flood.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 14
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-flood.XXXXXX)
at_exit 'rm -rf "$tmp"'

per_tick=128  # the drain bound under test (the rx ring holds 512)
run() {  # NAME FLOOD_COUNT
  local p_peer p_keel
  read -r p_peer p_keel < <($py "$here/free_ports.py" 2)
  cat >"$tmp/$1.toml" <<CONF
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
max_pdus_per_tick = $per_tick
[scripted_ownship]
enabled = true
depth_m = 30
[[scripted_ownship.leg]]
duration_s = 4
speed_mps = 5
[[scripted_ownship.leg]]
duration_s = 4
speed_mps = 5
turn_rate_dps = 6
CONF
  $py "$here/dis_peer.py" --listen "$p_peer" --to "$p_keel" --out "$tmp/$1.rx" --seconds 9 --entities 3 \
    --flood "$2" --flood-from 2 &
  local peer=$!
  for _ in $(seq 50); do [[ -f $tmp/$1.rx.ready ]] && break; sleep 0.1; done
  "$keel" run --config "$tmp/$1.toml" --duration 10 --quiet >"$tmp/$1.json" 2>"$tmp/$1.err"
  local rc=$?
  wait "$peer"
  if ((rc == 0)); then ok "$1 run exits 0"; else nok "$1 run exits 0 (rc $rc)"; tail -5 "$tmp/$1.err"; fi
}

run baseline 0
run flood 60000

tap_run $py - "$tmp" "$per_tick" <<'PY'
import json, sys
tmp = sys.argv[1]
def load(n):
    return json.loads(open('%s/%s.json' % (tmp, n)).read().strip().splitlines()[-1])
base, fl = load('baseline'), load('flood')
peer = json.load(open(tmp + '/flood.rx.flood.json'))
sent = peer['malformed']
def ok(c, what):
    print(('ok - ' if c else 'not ok - ') + what)
d, t = fl['dis'], fl['dis']['transport']
malformed = sum(sent.values())
ok(malformed == 60000, 'peer sent %d malformed datagrams' % malformed)
# Every datagram that reached the socket is accounted for: too big, dropped at the ring
# (the kernel was behind), or taken into the kernel.
ok(t['rx_datagrams'] == d['datagrams'] + t['rx_ring_drops'] + t['rx_oversize'],
   'received %d = kernel %d + ring drops %d + oversize %d'
   % (t['rx_datagrams'], d['datagrams'], t['rx_ring_drops'], t['rx_oversize']))
skipped = sum(d['skipped_by_type'].values())
valid = d['received_by_type'].get('1', 0)
ok(d['pdus'] == d['datagrams'] and d['refused'] + skipped + valid == d['pdus'],
   'every datagram decoded, refused or skipped (%d = %d refused + %d skipped + %d ES)'
   % (d['pdus'], d['refused'], skipped, valid))
rej = fl['rejected']
reasons = ['dis.truncated', 'dis.length_mismatch', 'dis.count_overrun', 'dis.unknown_version', 'dis.non_finite']
ok(all(rej.get(r, 0) > 0 for r in reasons), 'refused by reason: %s' % {r: rej.get(r, 0) for r in reasons})
ok(sum(rej.get(r, 0) for r in reasons) == d['refused'], 'reason counts sum to the refusals (%d)' % d['refused'])
lost = t['rx_socket_drops'] + t['rx_ring_drops'] + t['rx_oversize']
counted = d['refused'] + skipped + lost
# Valid ES dropped at the ring with the flood are counted too (at most the ES not taken in).
ok(malformed <= counted <= malformed + peer['es_sent'] - valid,
   'all %d malformed datagrams counted: %d refused, %d skipped, %d I/O drops '
   '(socket %d, ring %d, oversize %d)' % (malformed, d['refused'], skipped, lost, t['rx_socket_drops'],
                                          t['rx_ring_drops'], t['rx_oversize']))
ok(fl['dis']['es_sent_by_reason'] == base['dis']['es_sent_by_reason'],
   'own ship Entity State decisions unchanged (%s)' % fl['dis']['es_sent_by_reason'])
ok(fl['dis_remote_entities'] == 3 == base['dis_remote_entities'],
   'remote entities: %d (baseline %d)' % (fl['dis_remote_entities'], base['dis_remote_entities']))
mk = sorted(r['marking'] for r in fl['dis_remote'])
ok(mk == ['PEER1', 'PEER2', 'PEER3'], 'contacts are the three peers (%s), no entity from the flood' % mk)
ok(fl['allocs_after_freeze'] == 0, 'allocs_after_freeze == 0 under the flood')
# The flood must not make the kernel's ticks heavier: its intake per tick is bounded by
# max_pdus_per_tick (deterministic), and the mean tick stays far inside a period. Wall and
# CPU maxima are printed, not bounded: on a 2-core VM one preempted tick took 95 ms of wall
# time in CI while its work stayed small (timing belongs to make bench).
per_tick = int(sys.argv[2])
ok(fl['max_inputs_per_tick'] <= per_tick + base['max_inputs_per_tick'],
   'no tick drained more than max_pdus_per_tick (%d) beyond the baseline\'s %d inputs (max %d)'
   % (per_tick, base['max_inputs_per_tick'], fl['max_inputs_per_tick']))
mean_us = lambda r: sum(p['mean_us'] for p in r['phase_time'].values())
ok(mean_us(fl) < 5000, 'mean tick %.0f us under the flood (baseline %.0f us), far inside the 20 ms period'
   % (mean_us(fl), mean_us(base)))
print('# worst tick: %d us wall, %d us CPU under the flood; %d us wall, %d us CPU baseline'
      % (fl['max_tick_us'], fl['max_tick_cpu_us'], base['max_tick_us'], base['max_tick_cpu_us']))
PY
