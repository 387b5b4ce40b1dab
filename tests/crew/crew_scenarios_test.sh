#!/usr/bin/env bash
# Issue 4 acceptance through `keel batch --scenario config/scenarios/crew_*.toml`, judged
# from the JSON summary (crew object, rejected counts) and the CSV, plus `keel replay` of
# the helm race. Keys are generated here, in a temporary directory (keel keygen).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 28
root=${KEEL_ROOT:?}
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$tmp"

keys=$tmp/crew-keys.toml
if "$keel" keygen "$keys" --station 1:helm-console --station 2:ood-panel --station 3:weapons-console >/dev/null; then
  ok "keel keygen writes a key file for stations 1, 2, 3"
else
  nok "keel keygen failed"
fi
[[ $(stat -c %a "$keys") == 600 ]] && ok "key file mode is 0600" || nok "key file mode $(stat -c %a "$keys")"

batch() {  # NAME [extra args]
  local name=$1
  shift
  "$keel" batch --scenario "$root/config/scenarios/$name.toml" --out "$tmp/$name.csv" --crew-keys "$keys" \
    --quiet "$@" >"$tmp/$name.json" 2>"$tmp/$name.err"
}
judge() {  # NAME WHAT PYTHON-EXPR over rows r (CSV), summary d, crew c; returns (ok, detail)
  tap_run /usr/bin/python3 - "$tmp/$1.csv" "$tmp/$1.json" "$2" "$3" <<'PY'
import csv, json, math, sys
try:
    rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(open(sys.argv[1]))]
except Exception:
    rows = []
d = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
c = d.get("crew", {})
rej = d.get("rejected", {})
what, expr = sys.argv[3], sys.argv[4]
def angerr(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)
env = {"r": rows, "d": d, "c": c, "rej": rej, "angerr": angerr, "math": math}
try:
    ok, detail = eval(expr, env)
except Exception as e:  # a broken check is a failure, never a pass
    ok, detail = False, "check raised %r" % e
print(("ok - " if ok else "not ok - ") + what + " (" + detail + ")")
PY
}
run() {  # NAME: batch it, report the exit
  if batch "$@"; then
    ok "keel batch $1 exits 0"
    return 0
  fi
  nok "keel batch $1: $(head -c 600 "$tmp/$1.err")"
  return 1
}

# 1. A Weapons station ordering rudder changes nothing and is counted.
if run crew_weapons_rudder; then
  judge crew_weapons_rudder "weapons station's rudder orders are ignored, its tube order applies" \
    '(c["holders"]["weapons"] == 3 and c["controls"]["rudder_deg"] == 0 and c["controls"]["tube"] == 2 and max(abs(x["rudder_deg"]) for x in r) < 1e-9, "holders %s rudder %s tube %s" % (c["holders"], c["controls"]["rudder_deg"], c["controls"]["tube"]))'
  judge crew_weapons_rudder "both refusals counted by reason" \
    '(rej.get("crew.field_not_owned") == 1 and rej.get("crew.not_holder") == 1, "rejected %s" % rej)'
  judge crew_weapons_rudder "allocs_after_freeze = 0 with the arbiter attached" \
    '(d["allocs_after_freeze"] == 0 and d["frees_after_freeze"] == 0, "%d allocs" % d["allocs_after_freeze"])'
fi

# 2. Two stations claiming the helm in one tick: same winner live and in replay.
if run crew_helm_race --log "$tmp/race.keellog"; then
  judge crew_helm_race "the lower station id wins the helm; the other is refused naming the holder" \
    '(c["holders"]["helmsman"] == 1 and rej.get("crew.role_held") == 1 and rej.get("crew.not_holder") == 1 and c["controls"]["rudder_deg"] == 5, "holders %s rejected %s rudder %s" % (c["holders"], rej, c["controls"]["rudder_deg"]))'
  if "$keel" replay "$tmp/race.keellog" --quiet >"$tmp/race-replay.json" 2>"$tmp/race-replay.err"; then
    ok "keel replay of the helm race exits 0"
  else
    nok "keel replay of the helm race: $(head -c 400 "$tmp/race-replay.err")"
  fi
  tap_run /usr/bin/python3 - "$tmp/crew_helm_race.json" "$tmp/race-replay.json" <<'PY'
import json, sys
a = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
b = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
same = a["state_hash"] == b["state_hash"] and a["crew"]["holders"] == b["crew"]["holders"] and a["rejected"] == b["rejected"]
print(("ok - " if same and not b.get("replay_diverged", True) else "not ok - ") +
      "replay resolves the race identically (state_hash %s / %s, holders %s / %s, rejected %s / %s)" %
      (a["state_hash"], b["state_hash"], a["crew"]["holders"], b["crew"]["holders"], a["rejected"], b["rejected"]))
PY
  # A second live batch run gives the same hash (inputs are the same bytes).
  batch crew_helm_race
  tap_run /usr/bin/python3 -c "import json,sys; print('ok - a second batch run of the race has the same state_hash' if json.loads(open('$tmp/crew_helm_race.json').read().strip().splitlines()[-1])['state_hash'] == json.loads(open('$tmp/race-replay.json').read().strip().splitlines()[-1])['state_hash'] else 'not ok - a second batch run of the race differs')"
fi

# 3. A forged MAC, a replayed frame and an unknown station are each refused and counted.
if run crew_auth_refusals; then
  judge crew_auth_refusals "forged MAC, replayed frame and unknown station each counted once" \
    '(rej.get("crew.bad_mac") == 1 and rej.get("crew.replay") == 1 and rej.get("crew.unknown_station") == 1, "rejected %s" % rej)'
  judge crew_auth_refusals "only the authentic order applied" \
    '(c["controls"]["ordered_course_deg"] == 30 and c["holders"]["ood"] == 1, "ordered_course %s" % c["controls"]["ordered_course_deg"])'
fi

# 4. A relief hands the helm over with no gap in ownership; a stale claim is never granted.
if run crew_relief; then
  judge crew_relief "helm passes from station 1 to station 2 (the first pending request, not a stale or later one) with no tick unowned" \
    '(c["holders"]["helmsman"] == 2 and c["helm_free_ticks"] == 0 and c["autohelm_ticks"] == 0 and c["handovers"] == 2 and rej.get("crew.role_held") == 3 and c["reliefs_expired"] == 1 and c["reliefs"]["helmsman"]["to"] == 2 and abs(c["reliefs"]["helmsman"]["asked_at_s"] - 30) < 1e-3, "holders %s helm_free_ticks %s autohelm_ticks %s handovers %s rejected %s reliefs %s expired %s" % (c["holders"], c["helm_free_ticks"], c["autohelm_ticks"], c["handovers"], rej, c.get("reliefs"), c.get("reliefs_expired")))'
  judge crew_relief "the new helmsman steers" '(c["controls"]["rudder_deg"] == 3, "rudder %s" % c["controls"]["rudder_deg"])'
fi

# 5. One station holding all roles dives to 100 m, turns to 090 and comes to standard speed.
if run crew_single_operator; then
  judge crew_single_operator "one station holds every role, the autohelm steers by its orders" \
    '(c["holders"] == {"helmsman": "autohelm", "ood": 1, "weapons": 1} and c["autohelm_engaged"] and rej == {}, "holders %s rejected %s" % (c["holders"], rej))'
  judge crew_single_operator "at 100 m within 2 ft, on 090 within 2 deg, at standard speed (last 5 min)" \
    '(lambda t: (max(abs(x["depth_m"] - 100) for x in t) < 0.6096 and max(angerr(x["heading_deg"], 90) for x in t) < 2 and abs(t[-1]["u_mps"] / 0.514444 - 9.87) < 0.3 and c["controls"]["eot"] == "ahead_standard", "max |dz| %.3f m, max |dpsi| %.3f deg, %.2f kn, eot %s" % (max(abs(x["depth_m"] - 100) for x in t), max(angerr(x["heading_deg"], 90) for x in t), t[-1]["u_mps"] / 0.514444, c["controls"]["eot"])))([x for x in r if x["t_s"] >= 600])'
fi

# 6. Helm console lost: the autohelm holds depth within 2 ft and course within 2 deg.
if run crew_helm_lost; then
  judge crew_helm_lost "console-lost alarm, the helm falls to the autohelm" \
    '("console_lost" in c["alarms"] and "autohelm_engaged" in c["alarms"] and c["holders"]["helmsman"] == "autohelm" and c["stations_lost"] == 1, "alarms %s holders %s" % (c["alarms"], c["holders"]))'
  judge crew_helm_lost "from the loss on: depth within 2 ft of 60 m, course within 2 deg of 000" \
    '(lambda t: (len(t) > 1000 and max(abs(x["depth_m"] - 60) for x in t) < 0.6096 and max(angerr(x["heading_deg"], 0) for x in t) < 2, "%d s judged, max |dz| %.3f m (%.2f ft), max |dpsi| %.3f deg" % (len(t), max(abs(x["depth_m"] - 60) for x in t), max(abs(x["depth_m"] - 60) for x in t) / 0.3048, max(angerr(x["heading_deg"], 0) for x in t))))([x for x in r if x["t_s"] >= 120])'
  judge crew_helm_lost "allocs_after_freeze = 0" '(d["allocs_after_freeze"] == 0, "%d" % d["allocs_after_freeze"])'
fi

# 7. Bench mode only behind the flag, and shown.
if run crew_auth_refusals --crew-bench-mode; then
  judge crew_auth_refusals "--crew-bench-mode is shown in the summary and alarms; MACs are not checked" \
    '(c["bench_mode"] and "bench_mode" in c["alarms"] and "crew.bad_mac" not in rej, "bench_mode %s alarms %s rejected %s" % (c["bench_mode"], c["alarms"], rej))'
fi
grep -q "BENCH MODE" "$tmp/crew_auth_refusals.err" && ok "bench mode is announced on stderr" || nok "bench mode not announced"

# 8. A scenario naming a station without a key is a configuration error naming it.
"$keel" batch --scenario "$root/config/scenarios/crew_weapons_rudder.toml" --quiet --crew-keys "$tmp/none.toml" \
  >/dev/null 2>"$tmp/nokey.err"; rc=$?
[[ $rc -eq 3 ]] && grep -q "station 3 has no key" "$tmp/nokey.err" && ok "a station without a key: exit 3 naming station 3" \
  || nok "station without a key: exit $rc: $(head -c 300 "$tmp/nokey.err")"
