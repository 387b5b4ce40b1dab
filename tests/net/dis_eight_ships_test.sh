#!/usr/bin/env bash
# Issue 16 item 12 (scale): eight `keel run` instances on loopback in one DIS exercise (multicast
# 239.1.2.3 on lo, all on one port, inside a network namespace created here), each seeing the
# other seven. Instance k (entity k, marking SHIPk) runs a scripted track of its own for
# 12 + 0.5 k simulated seconds. Checks, from each instance's summary at its end:
#  - it lists exactly seven remote entities, the other seven, by id and marking;
#  - every other instance still sending at that moment (j > k) is dead-reckoned within the
#    DIS position threshold (1 m) of its true position (tests/net/dis_oracle.py), between updates;
#  - no allocation after freeze, its own echoes ignored, its 50 Hz slots kept (5 % slack: eight
#    unprivileged processes on a shared host).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
n=8
plan $((1 + n * 4 + 1))
here=$(cd "$(dirname "$0")" && pwd)
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-dis-eight.XXXXXX)
at_exit 'rm -rf "$tmp"'

if ! unshare -rn true 2>/dev/null; then
  for _ in $(seq $((1 + n * 4 + 1))); do skip "unshare -rn (user network namespaces) not permitted here"; done
  exit 0
fi

# Instance k: starts 300 m * k north, heading 40 k degrees; legs (duration, speed, turn rate).
legs_of() {
  local k=$1
  # The last leg turns (2..4 deg/s) so every estimate is checked off the straight line.
  echo "3,$((3 + k % 3)),0 3,4,$((k % 2 == 0 ? 4 : -4)) 4,5,$((k - 4)) 12,5,$((k % 2 == 0 ? 2 + k % 3 : -2 - k % 3))"
}
for k in $(seq $n); do
  {
    cat <<EOC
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
entity = $k
marking = "SHIP$k"
mode = "multicast"
address = "239.1.2.3:3000"
listen = "0.0.0.0:3000"
interface = "127.0.0.1"
[scripted_ownship]
enabled = true
north_m = $((300 * k))
depth_m = 80
heading_deg = $((40 * k))
EOC
    for leg in $(legs_of "$k"); do
      IFS=, read -r d u r <<<"$leg"
      printf '[[scripted_ownship.leg]]\nduration_s = %s\nspeed_mps = %s\nturn_rate_dps = %s\n' "$d" "$u" "$r"
    done
  } >"$tmp/s$k.toml"
done

# All eight in one namespace: lo with a multicast route, nothing else.
export tmp keel n
unshare -rn bash -c '
  ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || exit 9
  pids=()
  for k in $(seq $n); do
    d=$(awk -v k=$k "BEGIN { print 12 + 0.5 * k }")
    "$keel" run --config "$tmp/s$k.toml" --duration "$d" --quiet >"$tmp/s$k.json" 2>"$tmp/s$k.err" &
    pids+=($!)
  done
  rc=0
  for p in "${pids[@]}"; do wait "$p" || rc=$?; done
  exit $rc
'
rc=$?
check "eight instances in one multicast exercise all exit 0 (rc $rc$( ((rc)) && head -c 300 "$tmp"/s*.err | tr '\n' ' '))" \
  test $rc -eq 0

legs_all=""
for k in $(seq $n); do legs_all+="$k:$(legs_of "$k" | tr ' ' ';') "; done
tap_run $py - "$tmp" "$here" "$n" "$legs_all" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[2])
import dis_oracle as o
tmp, n = sys.argv[1], int(sys.argv[3])
legs = {}
for item in sys.argv[4].split():
    k, s = item.split(":")
    legs[int(k)] = [tuple(float(x) for x in leg.split(",")) for leg in s.split(";")]
tracks = {k: o.Track((36.9, -75.0), 300 * k, 0, 80, 40 * k, legs[k]) for k in range(1, n + 1)}
def ok(c, what):
    print(("ok - " if c else "not ok - ") + what)
worst = 0.0
pairs = 0
for k in range(1, n + 1):
    try:
        s = json.loads(open("%s/s%d.json" % (tmp, k)).read().strip().splitlines()[-1])
    except Exception as e:
        for _ in range(4):
            ok(False, "instance %d summary readable (%s)" % (k, e))
        continue
    seen = sorted((tuple(r["id"]), r["marking"]) for r in s["dis_remote"])
    want = sorted(((20, 30, j), "SHIP%d" % j) for j in range(1, n + 1) if j != k)
    ok(s["dis_remote_entities"] == n - 1 and seen == want,
       "instance %d lists the other seven (%d remote: %s)" % (k, s["dis_remote_entities"],
                                                           " ".join(m for _, m in seen)))
    errs = []
    for r in s["dis_remote"]:
        j = r["id"][2]
        if j <= k:
            continue  # j stopped first: its last state is extrapolated past its end
        truth, _, _ = tracks[j].truth(r["sender_time_s"])
        errs.append((math.dist(r["ecef_m"], truth), j, r["age_s"]))
    e = max(errs)[0] if errs else 0.0
    worst = max(worst, e)
    pairs += len(errs)
    ok(len(errs) == n - k and e < 1.0,
       "instance %d dead-reckons the %d still sending within 1 m (worst %.3f m)" % (k, len(errs), e))
    ok(s["allocs_after_freeze"] == 0 and s["dis"]["own_echoes"] >= 1,
       "instance %d: allocs_after_freeze %d, own echoes ignored %d" % (k, s["allocs_after_freeze"], s["dis"]["own_echoes"]))
    # Eight processes share this machine with whatever else runs (no memory locking, no FIFO
    # priority here): a slot skipped now and then is the host's, not the protocol's.
    ok(s["skipped_slots"] <= 0.05 * s["ticks"],
       "instance %d kept its 50 Hz slots (%d ticks, %d skipped, %d overruns, worst lateness %.1f ms)"
       % (k, s["ticks"], s["skipped_slots"], s["overruns"], s["max_lateness_us"] / 1000.0))
ok(pairs == n * (n - 1) // 2, "%d pairs checked, worst dead-reckoning error %.3f m" % (pairs, worst))
PY
exit $((fails > 0))
