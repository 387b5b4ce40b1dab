#!/usr/bin/env bash
# Scenarios double as regression tests (issue 13, Deliver 3): every scenario shipped in
# config/scenarios/ carries [[expect]] entries and passes `keel batch --check`; a vehicle
# file with a perturbed coefficient (the rudder's yaw moment N_uu_delta_rs cut to a fifth)
# makes the turning circle fail with a readable table of expected, got and difference and
# exit 5; the check itself refuses malformed expectations with file:line: key.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
scenarios=("${KEEL_ROOT:?}"/config/scenarios/*.toml)
plan $((11 + ${#scenarios[@]}))  # one per shipped scenario, then 11
keel=${KEEL_BIN:?}/keel
root=${KEEL_ROOT:?}
tmp=$(mktemp -d /tmp/keel-check.XXXXXX)
at_exit 'rm -rf "$tmp"'
"$keel" keygen "$tmp/keys.toml" --station 1:a --station 2:b --station 3:c >/dev/null

n=0
for f in "$root"/config/scenarios/*.toml; do
  name=$(basename "$f" .toml)
  n=$((n + 1))
  if ! grep -q '^\[\[expect\]\]' "$f"; then
    nok "$name carries no [[expect]] entries"
    continue
  fi
  (cd "$root" && "$keel" batch --check --scenario "$f" --crew-keys "$tmp/keys.toml" --quiet) >"$tmp/$name.out" 2>"$tmp/$name.err"
  rc=$?
  checks=$(grep -c '  \(ok\|FAIL\)$' "$tmp/$name.out")
  if ((rc == 0)); then
    ok "keel batch --check $name: $checks checks pass"
  else
    nok "keel batch --check $name exits $rc: $(grep -v '^{' "$tmp/$name.out" | head -30) $(head -c 300 "$tmp/$name.err")"
  fi
done
check "every shipped scenario was checked ($n)" test "$n" -ge 10

# A perturbed vehicle: the rudder's yaw moment is a fifth of the SSN's.
sed -E 's/^N_uu_delta_rs = \{ value = [-0-9.eE]+/N_uu_delta_rs = { value = 0.00050386/' "$root/config/vehicles/ssn.toml" >"$tmp/ssn-weak-rudder.toml"
check "the perturbed vehicle file differs in N_uu_delta_rs only" \
  test "$(diff "$root/config/vehicles/ssn.toml" "$tmp/ssn-weak-rudder.toml" | grep -c '^[<>]')" -eq 2
(cd "$root" && "$keel" batch --check --scenario config/scenarios/turning-circle-20deg-150rpm.toml \
  --vehicle "$tmp/ssn-weak-rudder.toml" --quiet) >"$tmp/weak.out" 2>"$tmp/weak.err"
rc=$?
check "the perturbed vehicle fails the turning circle: exit 5 (rc $rc)" test "$rc" -eq 5
grep -v '^{' "$tmp/weak.out" | sed 's/^/# /'
check "the failure is a table: header with the scenario and FAIL" \
  grep -q "keel batch --check config/scenarios/turning-circle-20deg-150rpm.toml: .* failed  FAIL" "$tmp/weak.out"
check "the table has the columns expected, got and difference" grep -qE '^  line +what +when +expected +got +difference' "$tmp/weak.out"
check "the table names the failing diameter check (east_m span) with its line" \
  grep -qE '^  [0-9]+ +east_m +300 \.\. 1500 s +span 219 \.\. 987 +.*span [+][0-9.]+ +FAIL$' "$tmp/weak.out"
check "the summary says how many failed" test "$(tail -n 1 "$tmp/weak.out" | /usr/bin/python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["check"]["failed"] > 0)')" = True

# Malformed expectations: configuration errors naming file:line: key.
cp "$root/config/scenarios/depth-hold-5mps.toml" "$tmp/bad.toml"
printf '\n[[expect]]\nfield = "depth_m"\nt_s = 10\nvalue = 3\n' >>"$tmp/bad.toml"
"$keel" batch --check --scenario "$tmp/bad.toml" --quiet >/dev/null 2>"$tmp/bad.err"
rc=$?
check "value without tolerance: exit 3 naming file:line: key ($(head -1 "$tmp/bad.err"))" \
  test "$rc" -eq 3 -a -n "$(grep -E "bad.toml:[0-9]+: expect.*tolerance: value and tolerance go together" "$tmp/bad.err")"
cp "$root/config/scenarios/depth-hold-5mps.toml" "$tmp/badcol.toml"
printf '\n[[expect]]\nfield = "depth_ft"\nat = "end"\nmin = 3\n' >>"$tmp/badcol.toml"
"$keel" batch --check --scenario "$tmp/badcol.toml" --quiet >/dev/null 2>"$tmp/badcol.err"
rc=$?
check "an unknown CSV column: exit 3 naming it and the allowed columns" \
  test "$rc" -eq 3 -a -n "$(grep -E "badcol.toml:[0-9]+: expect.field: 'depth_ft' is not a CSV column \(allowed: t_s, north_m" "$tmp/badcol.err")"
# A reference CSV: the run's own CSV is its reference (0 difference); shifted by 1 m it fails.
(cd "$root" && "$keel" batch --scenario config/scenarios/depth-hold-5mps.toml --out "$tmp/ref.csv" --quiet >/dev/null)
cp "$root/config/scenarios/depth-hold-5mps.toml" "$tmp/ref.toml"
printf '\n[[reference]]\nfile = "ref.csv"\nfield = "depth_m"\ntolerance = 0.001\n' >>"$tmp/ref.toml"
(cd "$root" && "$keel" batch --check --scenario "$tmp/ref.toml" --quiet) >"$tmp/ref.out" 2>&1
check "a reference CSV equal to the run passes" test $? -eq 0
/usr/bin/python3 - "$tmp/ref.csv" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
h = lines[0].split(",")
c = h.index("depth_m")
out = [lines[0]]
for l in lines[1:]:
    v = l.split(",")
    v[c] = repr(float(v[c]) + 1.0)
    out.append(",".join(v))
open(sys.argv[1], "w").write("\n".join(out) + "\n")
PY
(cd "$root" && "$keel" batch --check --scenario "$tmp/ref.toml" --quiet) >"$tmp/ref2.out" 2>&1
rc=$?
check "a reference 1 m off fails (exit 5) showing the difference -1" \
  test "$rc" -eq 5 -a -n "$(grep -E 'depth_m +rows of ref.csv +reference \+- 0.001 .* -1 +FAIL' "$tmp/ref2.out")"
exit $((fails > 0))
