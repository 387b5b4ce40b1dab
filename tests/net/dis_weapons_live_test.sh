#!/usr/bin/env bash
# Issue 10 acceptance, live: a torpedo attack run by `keel run --scenario` with DIS on
# loopback puts a Fire PDU, the torpedo's Entity State PDUs and a Detonation PDU on the wire,
# and tshark decodes them with the right munition type (2.7.225.1.10), firing entity (the own
# ship), target (the scenario contact, which enters the kernel as Entity State inputs), munition
# entity and event ids; the Detonation says entity impact. A short version of
# config/scenarios/torpedo-attack.toml (the same orders; a closer contact, quick tube
# transitions, a short run-to-enable) so it runs in ~40 s of real time.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 10
here=$(cd "$(dirname "$0")" && pwd)
root=${KEEL_ROOT:-$(cd "$here/../.." && pwd)}
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-weapons.XXXXXX)
at_exit 'rm -rf "$tmp"'
read -r p_peer p_keel < <($py "$here/free_ports.py" 2)

sed -e 's|^flood_time = { value = [0-9.]*|flood_time = { value = 1.0|' \
    -e 's|^door_time = { value = [0-9.]*|door_time = { value = 1.0|' \
    -e "s|^torpedo = \".*\"|torpedo = \"$tmp/torpedo.toml\"|" \
    "$root/config/vehicles/ssn.toml" >"$tmp/ssn.toml"
sed -e 's|^run_to_enable = { value = [0-9.]*|run_to_enable = { value = 300.0|' \
    "$root/config/weapons/heavyweight-torpedo.toml" >"$tmp/torpedo.toml"

cat >"$tmp/keel.toml" <<EOF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[dds]
enabled = false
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
heartbeat_s = 5.0
address = "127.0.0.1:$p_peer"
listen = "127.0.0.1:$p_keel"
EOF

cat >"$tmp/attack.toml" <<EOF
description = "torpedo attack, short (dis_weapons_live_test)"
vehicle = "$tmp/ssn.toml"
duration_s = 40
rate_hz = 50
[initial]
depth_m = 30.0
heading_deg = 0.0
speed_mps = 2.57
rpm = 50.6
[[contacts]]
marking = "MERCHANT"
entity_type = "1.3.0.17"
force_id = 3
north_m = 800
east_m = -100
course_deg = 90
speed_kn = 5
[[orders]]
t_s = 1
tube = 1
tube_flood = true
[[orders]]
t_s = 3
tube_door_open = true
[[orders]]
t_s = 5
tdc_bearing_deg = 354.0
tdc_range_m = 780
tdc_course_deg = 90
tdc_speed_kn = 5
tdc_enter = true
torpedo_aim = "tdc"
torpedo_speed_kn = 55
torpedo_depth_m = 10
[[orders]]
t_s = 6
torpedo_fire = true
EOF

$py "$here/dis_recorder.py" 127.0.0.1 "$p_peer" "$tmp/rx.txt" 8 &
rec=$!
for _ in $(seq 50); do [[ -f $tmp/rx.txt.ready ]] && break; sleep 0.1; done
"$keel" run --config "$tmp/keel.toml" --scenario "$tmp/attack.toml" --quiet >"$tmp/summary.json" 2>"$tmp/stderr.txt"
rc=$?
wait "$rec"
if ((rc == 0)); then ok "keel run --scenario (torpedo attack) with DIS exits 0"; else nok "keel run exits 0 (rc $rc)"; cat "$tmp/stderr.txt"; fi

tap_run $py - "$tmp" "$here" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
tmp = sys.argv[1]
try:
    summary = json.loads(open(tmp + '/summary.json').read().strip().splitlines()[-1])
except Exception:
    summary = {}
pdus = [bytes.fromhex(l.split()[1]) for l in open(tmp + '/rx.txt')]
def check(ok, what):
    print(('ok - ' if ok else 'not ok - ') + what)
    return ok
fields = ['dis.pdu_type', 'dis.entity_id_site', 'dis.entity_id_application', 'dis.entity_id_entity',
          'dis.site', 'dis.application', 'dis.event_number', 'dis.entityKind', 'dis.entityDomain',
          'dis.country', 'dis.category', 'dis.subcategory', 'dis.specific', 'dis.warhead', 'dis.fuse',
          'dis.detonation.result', 'dis.appearance']
rows = o.text2pcap_tshark(pdus, fields)
ids = lambda r, i: (r['dis.entity_id_site'][i], r['dis.entity_id_application'][i], r['dis.entity_id_entity'][i]) \
    if len(r['dis.entity_id_site']) > i else None
fires = [r for r in rows if r['dis.pdu_type'] == ['2']]
dets = [r for r in rows if r['dis.pdu_type'] == ['3']]
weapon_es = [r for r in rows if r['dis.pdu_type'] == ['1'] and ids(r, 0) == ('7', '11', '1000')]
def mk48(r):
    return bool(r['dis.entityKind']) and (r['dis.entityKind'][0], r['dis.entityDomain'][0], r['dis.country'][0],
            r['dis.category'][0], r['dis.subcategory'][0], r['dis.specific'][0]) == ('2', '7', '225', '1', '10', '0')
check(len(fires) == 1, 'one Fire PDU (%d)' % len(fires))
f = fires[0] if fires else None
check(f is not None and ids(f, 0) == ('7', '11', '42') and ids(f, 1) == ('7', '12', '1') and ids(f, 2) == ('7', '11', '1000'),
      'Fire: firing 7:11:42 (own ship), target 7:12:1 (the scenario contact), munition 7:11:1000 (%s)'
      % ([ids(f, i) for i in range(3)] if f else None))
check(f is not None and f['dis.site'] == ['7'] and f['dis.application'] == ['11'] and f['dis.event_number'] == ['1'],
      'Fire: event id 7:11:1')
check(f is not None and mk48(f) and f['dis.warhead'] == ['1000'] and f['dis.fuse'] == ['3000'],
      'Fire: munition 2.7.225.1.10 (Mk 48 ADCAP), HE warhead, proximity fuse')
check(len(weapon_es) >= 10 and all(mk48(r) for r in weapon_es),
      'the torpedo in flight: %d Entity State PDUs of 7:11:1000, type 2.7.225.1.10' % len(weapon_es))
d = dets[0] if dets else None
check(len(dets) == 1 and d['dis.detonation.result'] == ['1'],
      'one Detonation PDU, result 1 entity impact (%s)' % [x['dis.detonation.result'] for x in dets])
check(d is not None and ids(d, 0) == ('7', '11', '42') and ids(d, 1) == ('7', '12', '1') and ids(d, 2) == ('7', '11', '1000')
      and d['dis.event_number'] == ['1'] and mk48(d),
      "Detonation: firing, target and munition ids, the Fire's event id, the munition type")
check(len(weapon_es) > 0 and (int(weapon_es[-1]['dis.appearance'][0], 0) >> 3) & 3 == 3,
      "the torpedo's last Entity State shows damage = destroyed")
w = summary.get('weapons', {})
dl = w.get('detonations') or [{}]
check(dl[0].get('result') == 'entity_impact' and dl[0].get('target') == 'MERCHANT' and summary.get('allocs_after_freeze') == 0,
      'summary: entity impact on MERCHANT, allocs_after_freeze 0 (%s)' % w.get('detonations'))
PY
