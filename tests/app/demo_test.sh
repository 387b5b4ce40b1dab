#!/usr/bin/env bash
# Issue 13 acceptance: `keel run --demo` (make run) as a newcomer meets it, and the demo as a
# deterministic regression run (`keel batch --demo`).
#  - live: the banner says what runs and how to attach; the status line shows depth, course
#    and speed changing within 30 s of simulated time; SIGINT ends it with exit 0, the JSON
#    summary and the input log's path; `keel replay` of that log gives the same state_hash;
#    the crew (stations 1, 2, 3) holds its roles with nothing refused; the run directory is
#    0700 and its key file 0600, with fresh keys every run (no compiled-in secret);
#  - batch: the Helmsman brings her to the OOD's 14 m and 090; the OOD marks the merchant
#    through the periscope and sends the solution; the Weapons Officer's torpedo hits it;
#  - a rig configuration without the operator's key file still refuses consoles.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../lib/tap.sh"
plan 30  # 17 shell checks, 10 from the batch block, 3 for the rig
. "$here/../panels_can/can_lib.sh"
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d /tmp/keel-demo.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
at_exit cleanup
last_json() { tail -n 1 "$1" | /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read()); print($2)"; }

# --- live, as make run does (the gateway on free ports: shared test machines) ---------------
p1=$(free_udp_port)
p2=$(free_udp_port)
while [[ $p2 == "$p1" ]]; do p2=$(free_udp_port); done
"$keel" run --demo --run-dir "$tmp/run" --no-realtime --demo-gateway "cannelloni:127.0.0.1:$p1:$p2" \
  >"$tmp/live.out" 2>"$tmp/live.err" &
kp=$!
pids+=("$kp")
# Wait (on the condition, not a fixed time) until the status line shows the boat changing:
# course off 000 by a degree and speed off its initial 8.0 kn; give up after 120 s wall.
changed=0
for ((i = 0; i < 1200; i++)); do
  if /usr/bin/python3 - "$tmp/live.err" <<'PY'; then changed=1; break; fi
import re, sys
lines = [l for l in open(sys.argv[1]) if l.startswith("keel: tick ")]
def fig(l, name):
    m = re.search(r"\| %s ([-0-9.]+)" % name, l)
    return float(m.group(1)) if m else None
ok = False
for l in lines:
    t = float(re.search(r" t=([0-9.]+)s", l).group(1))
    hdg, kn = fig(l, "hdg"), fig(l, "kn")
    if t <= 30.0 and hdg is not None and kn is not None and hdg >= 1.0 and abs(kn - 8.0) >= 0.3:
        ok = True
sys.exit(0 if ok else 1)
PY
  kill -0 "$kp" 2>/dev/null || break
  sleep 0.1
done
check "status line shows course and speed changing within 30 s of simulated time" test "$changed" -eq 1
kill -INT "$kp"
wait "$kp"
rc=$?
check "SIGINT ends keel run --demo with exit 0 (rc $rc)" test "$rc" -eq 0
check "banner says a three-person crew runs" grep -q "DEMO: a three-person crew" "$tmp/live.err"
check "banner says how to attach keel-console (station 4, the run's key file)" \
  grep -q -- "keel-console --can cannelloni:127.0.0.1:$p2:$p1 --station 4 --role all --key-file $tmp/run/crew-keys.toml" "$tmp/live.err"
check "banner says how to attach keel-listen" grep -q "keel-listen --topic vehicle_state" "$tmp/live.err"
check "banner names the DIS destination 127.0.0.1:3000" grep -q "DIS Entity State PDUs to 127.0.0.1:3000" "$tmp/live.err"
check "the OOD's orders are narrated" grep -q "OOD: make your depth 14 m" "$tmp/live.err"
check "the input log path is printed at the end" grep -q "keel replay $tmp/run/input.keellog" "$tmp/live.err"
check "summary: crew holders OOD 1, helm 2, weapons 3" test "$(last_json "$tmp/live.out" 'd["crew"]["holders"]')" = "{'helmsman': 2, 'ood': 1, 'weapons': 3}"
check "summary: nothing refused ($(last_json "$tmp/live.out" 'd["rejected"]'))" test "$(last_json "$tmp/live.out" 'sum(d["rejected"].values())')" -eq 0
check "summary: the crew's frames came in on CAN ($(last_json "$tmp/live.out" 'd["inputs"]') inputs)" \
  test "$(last_json "$tmp/live.out" 'd["inputs"]')" -gt 100
check "run directory is mode 0700" test "$(stat -c %a "$tmp/run")" = 700
check "key file is mode 0600" test "$(stat -c %a "$tmp/run/crew-keys.toml")" = 600
"$keel" replay "$tmp/run/input.keellog" --quiet >"$tmp/replay.out" 2>"$tmp/replay.err"
rc=$?
check "keel replay of the demo's log exits 0 (rc $rc)" test "$rc" -eq 0
a=$(last_json "$tmp/live.out" 'd["state_hash"]')
b=$(last_json "$tmp/replay.out" 'd["state_hash"]')
check "keel replay gives the same state_hash ($a = $b)" test -n "$a" -a "$a" = "$b"

# --- batch: the same crew on the simulated clock -------------------------------------------
"$keel" batch --demo --run-dir "$tmp/batch" --rate 50 --out "$tmp/demo.csv" --quiet >"$tmp/batch.out" 2>"$tmp/batch.err"
rc=$?
check "keel batch --demo exits 0 (rc $rc)" test "$rc" -eq 0
check "fresh keys every run (no compiled-in secret)" \
  test "$(grep '^key' "$tmp/run/crew-keys.toml" | md5sum)" != "$(grep '^key' "$tmp/batch/crew-keys.toml" | md5sum)"
# What the OOD orders and the Helmsman does (panels_can/crew_demo.cpp): 14 m (periscope
# depth of the SSN's [periscope]), 090 at t = 3 s; two thirds at 275 s; the attack from 280 s
# (scope up, five marks 302-422 s, solution sent at 430 s, tube 1 fired at 436 s); 60 m, 180,
# standard at 612 s. The SSN (issue 14: resistance from public power and speed figures) loses
# a third of her speed in the turn and turns at about 0.4 deg/s on 20 deg of rudder at
# 3.3 m/s, and rises at about 0.3 m/s at 5 deg of pitch, so by 300 s she is at periscope depth
# and on 090; a hand helmsman keeps depth within a couple of metres. The merchant (config/demo.toml) steers 225
# at 10 kn: the crew's solution is built from its marks and sonar bearings only.
tap_run /usr/bin/python3 - "$tmp/demo.csv" "$tmp/batch.out" <<'PY'
import csv, json, sys
r = [{k: float(v) for k, v in x.items()} for x in csv.DictReader(open(sys.argv[1]))]
d = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
def at(t): return min(r, key=lambda x: abs(x["t_s"] - t))
def ang(a, b): return abs((a - b + 180) % 360 - 180)
def check(ok, what): print(("ok - " if ok else "not ok - ") + what)
check(ang(at(300)["heading_deg"], 90) < 3, "batch demo: on 090 by 300 s (%.1f)" % at(300)["heading_deg"])
leg = max(ang(x["heading_deg"], 90) for x in r if 300 <= x["t_s"] <= 610)
check(leg < 5, "batch demo: holds 090 through the attack, 300-610 s (worst %.1f deg off)" % leg)
seg = [x for x in r if 300 <= x["t_s"] <= 610]
dev = max(abs(x["depth_m"] - 14) for x in seg)
check(dev < 2.5, "batch demo: within 2.5 m of periscope depth 14 m from 300 s to 610 s (max %.1f)" % dev)
top = min(x["depth_m"] for x in r)
check(top > 11, "batch demo: never shallower than 11 m: the sail stays under (%.1f)" % top)
check(at(900)["depth_m"] > 40, "batch demo: going down to 60 m after 612 s (%.1f at 900 s)" % at(900)["depth_m"])
check(d["crew"]["holders"] == {"helmsman": 2, "ood": 1, "weapons": 3} and sum(d["rejected"].values()) == 0,
      "batch demo: crew 1/2/3, nothing refused (%s)" % d["rejected"])
check(d["allocs_after_freeze"] == 0, "batch demo: allocs_after_freeze = 0 (%d)" % d["allocs_after_freeze"])
sn = d.get("sensors", {})
check(sn.get("marks") == 5 and sum(sn.get("mark_refusals", {}).values()) == 0,
      "batch demo: five periscope marks, none refused (%s)" % sn.get("marks"))
sent = sn.get("sent") or {}
check(bool(sent.get("converged")) and ang(sent.get("course_deg", 0), 225) < 10 and abs(sent.get("speed_kn", 0) - 10) < 2,
      "batch demo: the solution sent to fire control: course %.1f (true 225), %.1f kn (true 10)"
      % (sent.get("course_deg", -1), sent.get("speed_kn", -1)))
det = d.get("weapons", {}).get("detonations", [])
check(len(det) == 1 and det[0]["result"] == "entity_impact" and det[0]["target"] == "MERCHANT"
      and d["weapons"]["fire_control"]["solution_source"] == "sensors",
      "batch demo: tube 1's torpedo, aimed on the sensors' solution, hits the merchant (%s)" % det)
PY

# --- a rig configuration without the operator's key file still refuses consoles ----------
cfg=$(can_test_config "$tmp")
"$keel" keygen "$tmp/console-keys.toml" --station 1:helm-console --station 2:weapons-console >/dev/null
can_frame_script >"$tmp/script.txt"
"$KEEL_BIN/keel-cantool" log --key-file "$tmp/console-keys.toml" --iface cannelloni <"$tmp/script.txt" >"$tmp/frames.log"
"$keel" run --config "$cfg" --no-realtime --quiet --crew-keys "$tmp/no-such-keys.toml" --duration 8 \
  --can "cannelloni:127.0.0.1:$p1:$p2" >"$tmp/rig.out" 2>"$tmp/rig.err" &
kp=$!
pids+=("$kp")
for ((i = 0; i < 200; i++)); do grep -q "keel: can on" "$tmp/rig.err" 2>/dev/null && break; sleep 0.05; done
"$KEEL_BIN/keel-cantool" play --can "cannelloni:127.0.0.1:$p2:$p1" "$tmp/frames.log" 2>"$tmp/play.err"
wait "$kp"
check "rig without a key file warns naming it" grep -q "no key file at $tmp/no-such-keys.toml" "$tmp/rig.err"
n=$(last_json "$tmp/rig.out" 'd["rejected"].get("crew.unknown_station", 0)')
check "rig without a key file refuses the consoles' frames ($n crew.unknown_station)" test "$n" -gt 10
check "rig without a key file: no console took the helm" test "$(last_json "$tmp/rig.out" 'd["crew"]["holders"]["helmsman"]')" != 1
exit $((fails > 0))
