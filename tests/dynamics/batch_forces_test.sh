#!/usr/bin/env bash
# keel batch --forces (issue 14 item 10): the six forces and moments and their parts as CSV
# columns. The parts sum to the total; in steady straight and level flight the surge parts
# cancel (thrust = resistance); a neutrally buoyant boat at rest, submerged or floating
# surfaced, has no restoring heave; the default CSV is unchanged and --forces does not
# change the run.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 13
root=${KEEL_ROOT:?}
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$tmp" || bail "no temporary directory"

# The default header, as tools/plot and the scenario checks read it (app/csv_writer.hpp).
default=t_s,north_m,east_m,depth_m,roll_deg,pitch_deg,heading_deg,u_mps,v_mps,w_mps,p_dps,q_dps,r_dps,rudder_deg,stern_planes_deg,fairwater_planes_deg,rpm,mbt_fwd_level,mbt_aft_level,buoyancy_n,weight_n,speed_mps,lat_deg,lon_deg,surfaced,fault

run() {  # NAME SCENARIO [extra args]
  local name=$1 sc=$2
  shift 2
  "$keel" batch --quiet --scenario "$sc" --out "$tmp/$name.csv" "$@" >"$tmp/$name.json" 2>"$tmp/$name.err"
}

steady=$root/config/scenarios/steady-speed-200rpm.toml
run plain "$steady"
rc1=$?
run forces "$steady" --forces
rc2=$?
check "steady-speed-200rpm runs with and without --forces (rc $rc1 $rc2: $(head -c 200 "$tmp/forces.err"))" \
  test "$rc1" -eq 0 -a "$rc2" -eq 0
check "the default CSV header is unchanged (26 columns)" test "$(head -1 "$tmp/plain.csv")" = "$default"
check "without --forces the CSV is the --forces CSV less its force columns (same run, same rows)" \
  cmp -s "$tmp/plain.csv" <(cut -d, -f1-26 "$tmp/forces.csv")
h1=$(grep -o '"state_hash":"[0-9a-f]*"' "$tmp/plain.json")
check "--forces does not change the run (state hash ${h1:-none})" \
  test -n "$h1" -a "$h1" = "$(grep -o '"state_hash":"[0-9a-f]*"' "$tmp/forces.json")"
check "the force columns cost no allocation in the run phase ($(grep -o '"allocs_after_freeze":[0-9]*' "$tmp/forces.json"))" \
  grep -q '"allocs_after_freeze":0,' "$tmp/forces.json"

# A boat at rest on the surface, tanks blown: she floats where buoyancy equals weight.
cat >"$tmp/floating.toml" <<'TOML'
description = "SSN surfaced at rest, tanks blown: settles where B' = W"
vehicle = "config/vehicles/ssn.toml"
duration_s = 900
rate_hz = 10
output_interval_s = 10.0

[initial]
depth_m = 5.5
mbt_fwd_level = 0.0
mbt_aft_level = 0.0
TOML
run floating "$tmp/floating.toml" --forces
rc=$?
check "a surfaced SSN at rest runs with --forces (rc $rc: $(head -c 200 "$tmp/floating.err"))" test "$rc" -eq 0

tap_run /usr/bin/python3 - "$tmp/forces.csv" "$tmp/floating.csv" <<'PY'
import csv, sys
axes = [("X", "N"), ("Y", "N"), ("Z", "N"), ("K", "Nm"), ("M", "Nm"), ("N", "Nm")]
parts = ["hull", "rigid_body", "cross_flow", "control", "propulsion", "restoring", "surface"]
def ok(cond, what):
    print(("ok" if cond else "not ok") + " - " + what)
steady = list(csv.DictReader(open(sys.argv[1])))
floating = list(csv.DictReader(open(sys.argv[2])))
want = [f"{a}_{u}" for a, u in axes] + [f"{a}_{p}_{u}" for p in parts for a, u in axes]
header = list(steady[0].keys())
ok(header[26:] == want and len(header) == 74,
   f"--forces adds the 48 columns X_N .. N_Nm, then X_<part>_N .. N_<part>_Nm for {', '.join(parts)}")
# Parts sum to the total in every row and axis, within the rounding of %.10g.
worst, where = 0.0, ""
for rows in (steady, floating):
    for r in rows:
        for a, u in axes:
            vals = [float(r[f"{a}_{p}_{u}"]) for p in parts]
            total = float(r[f"{a}_{u}"])
            scale = sum(abs(v) for v in vals) + abs(total)
            err = abs(sum(vals) - total) / (scale if scale > 0 else 1.0)
            if err > worst:
                worst, where = err, f"{a} at t={r['t_s']}"
ok(worst < 1e-8, f"the parts sum to the total in every row ({len(steady) + len(floating)} rows x 6 axes; worst relative difference {worst:.2g} at {where or '-'})")
# Steady straight and level at 200 rpm (the last 5 minutes): thrust balances the resistance.
tail = [r for r in steady if float(r["t_s"]) >= 1500]
f = lambda r, k: float(r[k])
worst_ratio = max(abs(f(r, "X_hull_N") / f(r, "X_propulsion_N") + 1.0) for r in tail)
worst_total = max(abs(f(r, "X_N")) / f(r, "X_propulsion_N") for r in tail)
thrust = f(tail[-1], "X_propulsion_N")
ok(thrust > 1e5 and worst_ratio < 0.01 and worst_total < 1e-3,
   f"steady 200 rpm: propulsion {thrust:.6g} N = -hull resistance within {100 * worst_ratio:.3f} % (1 %), |X total| <= {100 * worst_total:.4f} % of it (0.1 %)")
# Straight ahead, no rudder: nothing lateral.
lat = max(abs(f(r, k)) for r in steady for k in ("Y_N", "K_Nm", "N_Nm", "Y_control_N", "N_control_Nm"))
ok(lat == 0.0, f"straight ahead, no rudder: Y, K, N and the lateral control forces are 0 (worst {lat:.3g})")
# Submerged at rest at t = 0 (ssn.toml: Weight = Buoyancy): no restoring heave or pitch.
r0 = steady[0]
ok(f(r0, "Z_restoring_N") == 0.0 and abs(f(r0, "M_restoring_Nm")) < 1.0 and f(r0, "X_propulsion_N") == 0.0,
   f"submerged, neutrally buoyant, at rest: restoring Z {f(r0, 'Z_restoring_N'):.3g} N, M {f(r0, 'M_restoring_Nm'):.3g} N m, no thrust")
# Surfaced at rest after 15 minutes: floating where B' = W (restoring heave ~ 0, a small
# fraction of the weight) with the hull partly out of the water.
last = floating[-1]
w = f(last, "weight_n")
zr = f(last, "Z_restoring_N")
ok(abs(zr) < 1e-3 * w and f(last, "buoyancy_n") < f(steady[0], "buoyancy_n") and f(last, "surfaced") == 1,
   f"surfaced at rest: restoring Z {zr:.4g} N = {abs(zr) / w:.2g} of the weight {w:.6g} N (< 1e-3), B' {f(last, 'buoyancy_n'):.6g} N below the submerged B")
PY

"$keel" batch --quiet --scenario "$steady" --forces >/dev/null 2>"$tmp/noout.err"
rc=$?
check "--forces without --out is a usage error naming --out (rc $rc: $(head -c 120 "$tmp/noout.err"))" \
  test "$rc" -ne 0 -a -n "$(grep -- '--forces needs --out' "$tmp/noout.err")"
