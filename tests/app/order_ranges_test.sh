#!/usr/bin/env bash
# Order ranges per vehicle (issue 14 item 4): a scenario can order the vehicle's own
# maximum rpm (beyond the generic 200 of the field table); an order above it is refused and
# counted (crew.out_of_range: the shaft keeps the last good order, as the issue's acceptance
# asks); a surface ordered past the vehicle's limit is clamped to it and counted (crew.clamped).
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
root=${KEEL_ROOT:?}
keel=${KEEL_BIN:?}/keel
plan 7
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$root" || bail "no KEEL_ROOT"

# SUBOFF with a 300 rpm shaft (the same hull: only MAX_RPM changes).
sed 's/^MAX_RPM = { value = 200.0,/MAX_RPM = { value = 300.0,/' config/vehicles/suboff.toml >"$tmp/fast.toml"
check "the 300 rpm vehicle differs in MAX_RPM only" test "$(diff config/vehicles/suboff.toml "$tmp/fast.toml" | grep -c '^[<>]')" -eq 2
scenario() {  # scenario FILE VEHICLE RPM RUDDER
  cat >"$1" <<TOML
vehicle = "$2"
duration_s = 60
[initial]
depth_m = 50
[[orders]]
t_s = 0.5
rpm = 100
[[orders]]
t_s = 1
rpm = $3
rudder_deg = $4
TOML
}
summary() { tail -n 1 "$1" | /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read()); print($2)"; }

scenario "$tmp/max.toml" "$tmp/fast.toml" 300 10
"$keel" batch --quiet --scenario "$tmp/max.toml" >"$tmp/max.out" 2>"$tmp/max.err"
rc=$?
check "ordering the vehicle's own maximum, 300 rpm, runs (rc $rc: $(head -c 200 "$tmp/max.err"))" test "$rc" -eq 0
check "... is obeyed and refuses nothing (ordered $(summary "$tmp/max.out" 'd["crew"]["controls"]["rpm"]'), refused $(summary "$tmp/max.out" 'd["rejected"]'))" \
  test "$(summary "$tmp/max.out" 'd["crew"]["controls"]["rpm"] == 300.0 and sum(d["rejected"].values()) == 0')" = True

scenario "$tmp/over.toml" "$tmp/fast.toml" 350 45
"$keel" batch --quiet --scenario "$tmp/over.toml" >"$tmp/over.out" 2>"$tmp/over.err"
rc=$?
check "an order above the maximum (350 rpm, 45 deg of rudder) still runs (rc $rc)" test "$rc" -eq 0
check "... the rpm is refused (the shaft keeps 100 rpm) and the rudder clamped to its 30 deg limit ($(summary "$tmp/over.out" '(d["crew"]["controls"]["rpm"], d["crew"]["controls"]["rudder_deg"])'))" \
  test "$(summary "$tmp/over.out" 'd["crew"]["controls"]["rpm"] == 100.0 and abs(d["crew"]["controls"]["rudder_deg"] - 30.0) < 1e-9')" = True
check "... and counted: crew.out_of_range once, crew.clamped once ($(summary "$tmp/over.out" 'd["rejected"]'))" \
  test "$(summary "$tmp/over.out" 'd["rejected"].get("crew.out_of_range", 0) == 1 and d["rejected"].get("crew.clamped", 0) == 1')" = True

# The SSN's 200 rpm: 250 is refused.
scenario "$tmp/ssn.toml" "config/vehicles/ssn.toml" 250 0
"$keel" batch --quiet --scenario "$tmp/ssn.toml" >"$tmp/ssn.out" 2>"$tmp/ssn.err"
check "the SSN (MAX_RPM 200): 250 rpm is refused and counted, the shaft keeps 100 ($(summary "$tmp/ssn.out" 'd["crew"]["controls"]["rpm"], d["rejected"]'))" \
  test "$(summary "$tmp/ssn.out" 'd["crew"]["controls"]["rpm"] == 100.0 and d["rejected"] == {"crew.out_of_range": 1}')" = True
