#!/usr/bin/env bash
# Acceptance: two `keel run` instances on loopback list each other as remote entities,
# dead-reckoned within 1 m of the other's true position between updates.
#  1. unicast on 127.0.0.1, each instance on its own port;
#  2. multicast 239.1.2.3 on lo inside a network namespace created here (unshare -rn), both on
#     one port: each also hears its own echo, which it ignores and counts.
# The check: at the end of its run an instance's summary holds its dead-reckoned estimate of
# the other (ECEF) and the other's timestamp extrapolated to that moment; the other's true
# track at that time comes from tests/net/dis_oracle.py. Only the instance that stops first
# is checked for the distance (the other keeps extrapolating a ship that stopped sending).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 25
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-two.XXXXXX)
at_exit 'rm -rf "$tmp"'

# conf NAME ENTITY MARKING MODE ADDRESS LISTEN INTERFACE HEADING NORTH LEGS...
conf() {
  local name=$1 entity=$2 marking=$3 mode=$4 address=$5 listen=$6 iface=$7 heading=$8 north=$9
  shift 9
  {
    cat <<EOF
[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[dds]
enabled = false
[dis]
exercise = 9
site = 20
application = 30
entity = $entity
marking = "$marking"
mode = "$mode"
address = "$address"
listen = "$listen"
interface = "$iface"
[scripted_ownship]
enabled = true
north_m = $north
depth_m = 80
heading_deg = $heading
EOF
    for leg in "$@"; do
      IFS=, read -r d u r <<<"$leg"
      printf '[[scripted_ownship.leg]]\nduration_s = %s\nspeed_mps = %s\nturn_rate_dps = %s\n' "$d" "$u" "$r"
    done
  } >"$tmp/$name.toml"
}

legs_a=(6,5,0 2,5,5 2,5,-5 3,6,3 5,6,0)
legs_b=(4,3,0 3,3.5,-4 5,4,2 6,4,0)

# judge_pair TAG SHORTER: the dead-reckoning check applies to the instance that stopped first (the
# other was still sending until its end); both are checked for the contact itself.
judge_pair() {
  tap_run $py - "$tmp" "$here" "$1" "${legs_a[*]}" "${legs_b[*]}" "$2" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
tmp, tag, shorter = sys.argv[1], sys.argv[3], sys.argv[6]
legs = lambda s: [tuple(float(x) for x in leg.split(',')) for leg in s.split()]
tracks = {1: o.Track((36.9, -75.0), 0, 0, 80, 0, legs(sys.argv[4])),
          2: o.Track((36.9, -75.0), 400, 0, 80, 90, legs(sys.argv[5]))}
def ok(c, what):
    print(('ok - ' if c else 'not ok - ') + tag + ': ' + what)
for me, other, name in ((1, 2, 'a'), (2, 1, 'b')):
    try:
        s = json.loads(open('%s/%s.json' % (tmp, name)).read().strip().splitlines()[-1])
    except Exception as e:
        ok(False, 'instance %s summary readable (%s)' % (name, e))
        continue
    ok(s['dis_remote_entities'] == 1, 'instance %s lists %d remote entity (want 1)' % (name, s['dis_remote_entities']))
    if not s['dis_remote']:
        continue
    r = s['dis_remote'][0]
    ok(r['id'] == [20, 30, other] and r['marking'] == 'SHIP%d' % other,
       'instance %s sees entity %s marked %s' % (name, r['id'], r['marking']))
    if name != shorter:
        continue
    truth, _, _ = tracks[other].truth(r['sender_time_s'])
    err = math.dist(r['ecef_m'], truth)
    ok(err < 1.0, 'instance %s dead-reckons the other within 1 m of its true position (%.3f m, %.2f s after its last update)'
       % (name, err, r['age_s']))
    ok(s['dis']['entity_updates'] >= 2, 'instance %s took %d updates' % (name, s['dis']['entity_updates']))
    ok(s['allocs_after_freeze'] == 0, 'instance %s allocs_after_freeze == 0' % name)
    if tag == 'multicast':
        ok(s['dis']['own_echoes'] >= 1, 'instance %s ignored %d own echoes' % (name, s['dis']['own_echoes']))
PY
}

run_pair() {  # MODE A_ADDR A_LISTEN B_ADDR B_LISTEN IFACE DUR_A DUR_B
  conf a 1 SHIP1 "$1" "$2" "$3" "$6" 0 0 "${legs_a[@]}"
  conf b 2 SHIP2 "$1" "$4" "$5" "$6" 90 400 "${legs_b[@]}"
  "$keel" run --config "$tmp/a.toml" --duration "$7" --quiet >"$tmp/a.json" 2>"$tmp/a.err" &
  local pa=$!
  "$keel" run --config "$tmp/b.toml" --duration "$8" --quiet >"$tmp/b.json" 2>"$tmp/b.err" &
  local pb=$!
  wait $pa; local ra=$?
  wait $pb; local rb=$?
  if ((ra == 0 && rb == 0)); then ok "$1: both instances exit 0"; else
    nok "$1: both instances exit 0 (rc $ra $rb)"; cat "$tmp/a.err" "$tmp/b.err"; fi
}

read -r pa pb < <($py "$here/free_ports.py" 2)
# The shorter run ends while the other ship turns: its estimate is between updates, off the
# straight line.
run_pair unicast "127.0.0.1:$pb" "127.0.0.1:$pa" "127.0.0.1:$pa" "127.0.0.1:$pb" "" 9.4 14
judge_pair unicast a
run_pair unicast "127.0.0.1:$pb" "127.0.0.1:$pa" "127.0.0.1:$pa" "127.0.0.1:$pb" "" 14 11.6
judge_pair unicast b

if unshare -rn true 2>/dev/null; then
  export -f conf run_pair ok nok
  export tmp keel
  export legs_a_s="${legs_a[*]}" legs_b_s="${legs_b[*]}"
  tap_run unshare -rn bash -c '
    ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || exit 1
    read -r -a legs_a <<<"$legs_a_s"; read -r -a legs_b <<<"$legs_b_s"
    run_pair multicast 239.1.2.3:3000 0.0.0.0:3000 239.1.2.3:3000 0.0.0.0:3000 127.0.0.1 14 7.3
  '
  judge_pair multicast b
else
  for _ in $(seq 9); do skip "multicast: unshare -rn (user network namespaces) not permitted here"; done
fi
