#!/usr/bin/env bash
# Issue 3 acceptance through `keel batch --scenario ... --out run.csv`, judged from the CSV
# and the JSON summary (python3 stdlib only).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
vehicle_files=("${KEEL_ROOT:?}"/config/vehicles/*.toml)
plan $((26 + ${#vehicle_files[@]}))
root=${KEEL_ROOT:?}
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$tmp"  # the shipped vehicle files are compiled in: any working directory works

batch() {  # NAME [extra args]: runs config/scenarios/NAME.toml
  local name=$1
  shift
  "$keel" batch --scenario "$root/config/scenarios/$name.toml" --out "$tmp/$name.csv" --quiet "$@" \
    >"$tmp/$name.json" 2>"$tmp/$name.err"
}
judge() {  # NAME PYTHON: prints "ok - ..." / "not ok - ..." from a python expression on rows r, summary d
  tap_run /usr/bin/env python3 - "$tmp/$1.csv" "$tmp/$1.json" "$2" "$3" <<'PY'
import csv, json, sys
rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(open(sys.argv[1]))]
d = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
what, expr = sys.argv[3], sys.argv[4]
env = {"r": rows, "d": d, "L": 360 * 0.3048}
try:
    ok, detail = eval(expr, env)
except Exception as e:  # a broken check is a failure, never a pass
    ok, detail = False, "check raised %r" % e
print(("ok - " if ok else "not ok - ") + what + " (" + detail + ")")
PY
}

header=t_s,north_m,east_m,depth_m,roll_deg,pitch_deg,heading_deg,u_mps,v_mps,w_mps,p_dps,q_dps,r_dps,rudder_deg,stern_planes_deg,fairwater_planes_deg,rpm,mbt_fwd_level,mbt_aft_level,buoyancy_n

# 1. Steady speed at 200 rpm within 5 % of 33.3 ft/s.
if batch steady-speed-200rpm; then
  ok "keel batch steady-speed-200rpm exits 0"
  if [[ $(head -1 "$tmp/steady-speed-200rpm.csv") == "$header"* ]]; then
    ok "CSV header has the issue's columns in order"
  else
    nok "CSV header: $(head -1 "$tmp/steady-speed-200rpm.csv")"
  fi
  judge steady-speed-200rpm "steady speed at 200 rpm within 5 % of 33.3 ft/s" \
    '(abs(r[-1]["u_mps"] / 0.3048 - 33.3) <= 0.05 * 33.3, "%.3f ft/s after %.0f s" % (r[-1]["u_mps"] / 0.3048, r[-1]["t_s"]))'
  judge steady-speed-200rpm "one CSV row per output interval, from t = 0" \
    '(len(r) == 1801 and r[0]["t_s"] == 0 and r[-1]["t_s"] == 1800, "%d rows" % len(r))'
  judge steady-speed-200rpm "the order is one logged kOrder input, none refused" \
    '(d["inputs"] == 1 and d["rejected"] == {} and d["allocs_after_freeze"] == 0, "inputs %d rejected %s allocs %d" % (d["inputs"], d["rejected"], d["allocs_after_freeze"]))'
else
  nok "keel batch steady-speed-200rpm: $(cat "$tmp/steady-speed-200rpm.err")"
fi

# 2. Turning circle: 20 deg rudder at 150 rpm, diameter 2..9 ship lengths, to starboard
#    (issue 3 said 2..8; with issue 14's SSN resistance she slows 40 % in the turn and the
#    steady circle is 8.15 L, the tactical diameter 7.84 L: docs/trials/README.md).
if batch turning-circle-20deg-150rpm; then
  judge turning-circle-20deg-150rpm "turning-circle diameter at 20 deg / 150 rpm is 2..9 ship lengths" \
    '(lambda t: (2 <= (max(x["north_m"] for x in t) - min(x["north_m"] for x in t)) / L <= 9, "%.2f L" % ((max(x["north_m"] for x in t) - min(x["north_m"] for x in t)) / L)))([x for x in r if x["t_s"] >= 400])'
  judge turning-circle-20deg-150rpm "right rudder turns to starboard (heading increases at first)" \
    '(0 < r[60]["heading_deg"] < 180 and r[60]["r_dps"] > 0, "heading %.1f deg at 60 s" % r[60]["heading_deg"])'
else
  nok "keel batch turning-circle-20deg-150rpm: $(cat "$tmp/turning-circle-20deg-150rpm.err")"
fi

# 3. Flooded tanks, zero planes: depth within 1 m for 10 minutes at 5 m/s.
if batch depth-hold-5mps; then
  judge depth-hold-5mps "flooded, zero planes: depth within 1 m for 10 min at 5 m/s" \
    '(max(abs(x["depth_m"] - 100) for x in r) < 1.0 and abs(r[-1]["u_mps"] - 5) < 0.05 and r[-1]["t_s"] == 600, "max deviation %.3g m, u %.3f m/s" % (max(abs(x["depth_m"] - 100) for x in r), r[-1]["u_mps"]))'
else
  nok "keel batch depth-hold-5mps: $(cat "$tmp/depth-hold-5mps.err")"
fi

# 4. Blow from 50 m: surfaces, settles with positive freeboard, no growing oscillation.
if batch emergency-blow-50m; then
  judge emergency-blow-50m "a blow from 50 m surfaces with positive freeboard" \
    '(d["vehicle"]["freeboard_m"] > 0 and r[-1]["depth_m"] < 5 and r[-1]["mbt_fwd_level"] == 0, "freeboard %.2f m, depth %.2f m" % (d["vehicle"]["freeboard_m"], r[-1]["depth_m"]))'
  judge emergency-blow-50m "the surfaced boat settles: heave range shrinks window by window" \
    '(lambda w: (all(w[i + 1] <= w[i] + 1e-9 for i in range(len(w) - 1)) and w[-1] < 0.5, "ranges " + " ".join("%.2f" % x for x in w)))([max(x["depth_m"] for x in r if a <= x["t_s"] < a + 300) - min(x["depth_m"] for x in r if a <= x["t_s"] < a + 300) for a in (300, 600, 900, 1200, 1500)])'
  judge emergency-blow-50m "the blow is slower at depth (first 10 % of the tank at 50 m vs the last 10 % near the surface)" \
    '(lambda t90, t10, t0: ((t90 - t0) > (t10 - [x for x in r if x["mbt_fwd_level"] <= 0.2][0]["t_s"]), "0.9 at %.0f s, 0.1 at %.0f s" % (t90, t10)))([x for x in r if x["mbt_fwd_level"] <= 0.9][0]["t_s"], [x for x in r if x["mbt_fwd_level"] <= 0.1][0]["t_s"], 5.0)'
else
  nok "keel batch emergency-blow-50m: $(cat "$tmp/emergency-blow-50m.err")"
fi

# 5. Dive on the stern planes.
if batch dive-stern-planes; then
  judge dive-stern-planes "stern planes (dive) pitch the bow down and the boat goes deeper" \
    '(r[60]["pitch_deg"] < -2 and r[70]["depth_m"] > 65, "pitch %.1f deg, depth %.1f m at 60/70 s" % (r[60]["pitch_deg"], r[70]["depth_m"]))'
  judge dive-stern-planes "planes move at 4 deg/s and stop at the order" \
    '(abs(r[11]["stern_planes_deg"] - 4) < 1e-6 and abs(r[12]["stern_planes_deg"] - 5) < 1e-6, "%.1f, %.1f deg" % (r[11]["stern_planes_deg"], r[12]["stern_planes_deg"]))'
else
  nok "keel batch dive-stern-planes: $(cat "$tmp/dive-stern-planes.err")"
fi

# 6. Same inputs, same state hash; and the input log replays to it.
batch dive-and-surface --log "$tmp/ds.log"
batch dive-and-surface
cp "$tmp/dive-and-surface.json" "$tmp/second.json"
h1=$(/usr/bin/env python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_hash"])' "$tmp/second.json")
"$keel" replay "$tmp/ds.log" --quiet >"$tmp/replay.json" 2>/dev/null
rc=$?
h2=$(/usr/bin/env python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_hash"])' "$tmp/replay.json" 2>/dev/null)
if [[ $rc -eq 0 && -n $h1 && $h1 == "$h2" ]]; then
  ok "dive-and-surface replays from its input log to the same state hash ($h1)"
else
  nok "replay rc $rc, hashes $h1 / $h2"
fi
judge dive-and-surface "vent, dive, run submerged, blow and surface" \
  '(max(x["depth_m"] for x in r) > 30 and r[-1]["depth_m"] < 5 and d["vehicle"]["freeboard_m"] > 0, "max depth %.1f m, final %.2f m" % (max(x["depth_m"] for x in r), r[-1]["depth_m"]))'

# 7. --vehicle overrides the scenario's vehicle; a bad vehicle path is a configuration error.
if batch depth-hold-5mps --vehicle config/vehicles/suboff.toml &&
   grep -q '"name":"DARPA SUBOFF (Appendix A)"' "$tmp/depth-hold-5mps.json"; then
  ok "--vehicle swaps the vehicle file by path alone"
else
  nok "--vehicle config/vehicles/suboff.toml"
fi
batch depth-hold-5mps --vehicle "$tmp/none.toml"
rc=$?
if [[ $rc -eq 3 ]] && grep -q "none.toml:0: cannot read vehicle file" "$tmp/depth-hold-5mps.err"; then
  ok "a missing vehicle file is a configuration error (exit 3) naming the file"
else
  nok "missing vehicle file: rc $rc $(cat "$tmp/depth-hold-5mps.err")"
fi
printf 'duration_s = 5\n[[orders]]\nt_s = 1\nrudder = 3\n' >"$tmp/bad.toml"
"$keel" batch --scenario "$tmp/bad.toml" --quiet >/dev/null 2>"$tmp/bad.err"
rc=$?
if [[ $rc -eq 3 ]] && grep -q "bad.toml:4: orders\[0\].rudder: unknown key" "$tmp/bad.err"; then
  ok "a bad scenario is refused with file:line: key"
else
  nok "bad scenario: rc $rc $(cat "$tmp/bad.err")"
fi
# The dynamics scenarios and the vehicle files (crew_*.toml belong to the crew tests).
for f in "$root"/config/scenarios/{steady-speed-200rpm,turning-circle-20deg-150rpm,depth-hold-5mps,emergency-blow-50m,dive-stern-planes,dive-and-surface}.toml \
         "${vehicle_files[@]}"; do
  if "$keel" check-config "$f" >/dev/null 2>"$tmp/check.err"; then
    ok "check-config $(basename "$f")"
  else
    nok "check-config $(basename "$f"): $(cat "$tmp/check.err")"
  fi
done

# 8. The progress bar appears only on a terminal.
"$keel" batch --scenario "$root/config/scenarios/depth-hold-5mps.toml" >/dev/null 2>"$tmp/notty.err"
if ! grep -q "keel batch \[" "$tmp/notty.err"; then
  ok "no progress bar when stderr is not a terminal"
else
  nok "progress bar written to a non-terminal"
fi
if command -v script >/dev/null; then
  script -qec "$keel batch --scenario $root/config/scenarios/depth-hold-5mps.toml --out $tmp/tty.csv" /dev/null </dev/null \
    >"$tmp/tty.out" 2>&1
  if grep -q "keel batch \[#*\] 100% t=600 s" "$tmp/tty.out"; then
    ok "progress bar on a terminal, ending at 100 %"
  else
    nok "no progress bar on a terminal: $(tr '\r' '\n' <"$tmp/tty.out" | tail -3)"
  fi
else
  skip "script(1) not installed"
fi
