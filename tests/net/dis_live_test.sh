#!/usr/bin/env bash
# Acceptance: `keel run` with DIS on loopback sends Entity State PDUs that tshark decodes to
# the own ship's true ECEF position (within 1 m), orientation, velocity, entity type and
# marking; at the heartbeat while steady and more often while manoeuvring; allocs_after_freeze
# stays 0. The own ship is the scripted track (app/scripted_ownship.hpp) whose truth
# tests/net/dis_oracle.py recomputes independently. A Python socket is the other simulator.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 13
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-live.XXXXXX)
at_exit 'rm -rf "$tmp"'
read -r p_peer p_keel < <($py "$here/free_ports.py" 2)

cat >"$tmp/keel.toml" <<EOF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[world]
origin_lat_deg = 36.9
origin_lon_deg = -75.0
[dis]
version = 7
exercise = 3
site = 7
application = 11
entity = 42
marking = "KEEL-A"
entity_type = [1, 4, 225, 3, 5, 1, 0]
heartbeat_s = 5.0
address = "127.0.0.1:$p_peer"
listen = "127.0.0.1:$p_keel"
[scripted_ownship]
enabled = true
north_m = 150
east_m = -80
depth_m = 60
heading_deg = 30
[[scripted_ownship.leg]]
duration_s = 12.5
speed_mps = 5
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 5
turn_rate_dps = 6
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 5
turn_rate_dps = -6
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 6
turn_rate_dps = 6
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 6
turn_rate_dps = -6
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 5
turn_rate_dps = 6
[[scripted_ownship.leg]]
duration_s = 1.5
speed_mps = 5
turn_rate_dps = -6
EOF

$py "$here/dis_recorder.py" 127.0.0.1 "$p_peer" "$tmp/rx.txt" 7 &
rec=$!
for _ in $(seq 50); do [[ -f $tmp/rx.txt.ready ]] && break; sleep 0.1; done
"$keel" run --config "$tmp/keel.toml" --duration 24 --quiet >"$tmp/summary.json" 2>"$tmp/stderr.txt"
rc=$?
wait "$rec"
if ((rc == 0)); then ok "keel run with DIS exits 0"; else nok "keel run with DIS exits 0 (rc $rc)"; cat "$tmp/stderr.txt"; fi

tap_run $py - "$tmp" "$here" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
tmp = sys.argv[1]
summary = json.loads(open(tmp + '/summary.json').read().strip().splitlines()[-1])
lines = [l.split() for l in open(tmp + '/rx.txt')]
pdus = [bytes.fromhex(h) for _, h in lines]
def check(ok, what):
    print(('ok - ' if ok else 'not ok - ') + what)
    return ok
check(len(pdus) >= 6, 'received %d Entity State PDUs from keel' % len(pdus))
fields = ['dis.proto_ver', 'dis.exer_id', 'dis.pdu_type', 'dis.pdu_length', 'dis.timestamp',
          'dis.entity_id_site', 'dis.entity_id_application', 'dis.entity_id_entity',
          'dis.entityKind', 'dis.entityDomain', 'dis.country', 'dis.category.subsurface', 'dis.subcategory',
          'dis.specific', 'dis.entity_marking', 'dis.entity_marking_character_set',
          'dis.entity_location.x', 'dis.entity_location.y', 'dis.entity_location.z',
          'dis.entity_orientation.psi', 'dis.entity_orientation.theta', 'dis.entity_orientation.phi',
          'dis.entity_linear_velocity.x', 'dis.entity_linear_velocity.y', 'dis.entity_linear_velocity.z',
          'dis.appearance']
rows = o.text2pcap_tshark(pdus, fields)
track = o.Track((36.9, -75.0), 150, -80, 60, 30,
                [(12.5, 5, 0), (1.5, 5, 6), (1.5, 5, -6), (1.5, 6, 6), (1.5, 6, -6), (1.5, 5, 6), (1.5, 5, -6)])
worst_pos = worst_ori = worst_vel = 0.0
header_ok = ident_ok = True
times = []
for r in rows:
    f = lambda k, i=0: float(r[k][i])
    header_ok &= r['dis.proto_ver'] == ['7'] and r['dis.exer_id'] == ['3'] and r['dis.pdu_type'] == ['1'] \
        and r['dis.pdu_length'] == ['144']
    ident_ok &= (r['dis.entity_id_site'], r['dis.entity_id_application'], r['dis.entity_id_entity']) == (['7'], ['11'], ['42'])
    ident_ok &= r['dis.entityKind'][0] == '1' and r['dis.entityDomain'][0] == '4' and r['dis.country'][0] == '225' \
        and r['dis.category.subsurface'][0] == '3' and r['dis.subcategory'][0] == '5' and r['dis.specific'][0] == '1'
    ident_ok &= r['dis.entity_marking'] == ['KEEL-A'] and r['dis.entity_marking_character_set'] == ['4', '1']
    t = f('dis.timestamp')  # relative timestamp = the sample's simulated time past the hour
    times.append(t)
    x, (psi, theta, phi), v = track.truth(t)
    got = (f('dis.entity_location.x'), f('dis.entity_location.y'), f('dis.entity_location.z'))
    worst_pos = max(worst_pos, math.dist(got, x))
    worst_ori = max(worst_ori, o.angle_diff(f('dis.entity_orientation.psi'), psi),
                    o.angle_diff(f('dis.entity_orientation.theta'), theta),
                    o.angle_diff(f('dis.entity_orientation.phi'), phi))
    gv = (f('dis.entity_linear_velocity.x'), f('dis.entity_linear_velocity.y'), f('dis.entity_linear_velocity.z'))
    worst_vel = max(worst_vel, math.dist(gv, v))
check(header_ok, 'headers: DIS 7, exercise 3, Entity State, length 144 (tshark)')
check(ident_ok, 'entity id 7:11:42, type 1:4:225:3:5:1:0, marking KEEL-A, DRM 4 (tshark)')
check(worst_pos < 1.0, 'tshark ECEF position within 1 m of the true track (worst %.2e m)' % worst_pos)
check(worst_ori < 2e-3, 'tshark psi/theta/phi match the true attitude (worst %.2e rad)' % worst_ori)
check(worst_vel < 1e-3, 'tshark ECEF velocity matches the true velocity (worst %.2e m/s)' % worst_vel)
steady = [t for t in times if t < 12.5]
gaps = [b - a for a, b in zip(steady, steady[1:])]
check(len(steady) == 3 and all(abs(g - 5.0) < 0.021 for g in gaps),
      'steady leg: sent at start and on the 5 s heartbeat only (times %s)' % ['%.2f' % t for t in steady])
man = [t for t in times if 12.5 <= t < 21.5]
check(len(man) >= 5 and max(b - a for a, b in zip(man, man[1:])) < 2.5,
      'manoeuvring (zig-zag): %d PDUs in 9 s, gaps under half the heartbeat (times %s)'
      % (len(man), ['%.2f' % t for t in man]))
rs = summary['dis']['es_sent_by_reason']
check(rs['orientation'] + rs['position'] >= 3 and rs['heartbeat'] >= 2,
      'summary reasons: %s' % rs)
check(summary['dis']['es_sent'] == len(pdus), 'summary es_sent %d == PDUs received %d' % (summary['dis']['es_sent'], len(pdus)))
check(summary['allocs_after_freeze'] == 0, 'allocs_after_freeze == 0 with DIS attached (%d)' % summary['allocs_after_freeze'])
check(summary['dis']['transport']['tx_errors'] == 0, 'no socket errors')
PY
