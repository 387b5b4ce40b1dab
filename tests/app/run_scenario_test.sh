#!/usr/bin/env bash
# keel run --scenario F: the scenario files keel batch runs, played live on the real clock.
# A scenario with a crew station (signed wire messages, a claim), a station-0 order and a
# fault: the orders land at their times (the CSV-free check: the live summary's controls and
# holders match keel batch of the same file), the run stops at duration_s, and keel replay of
# the live log gives the same state_hash.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
plan 11
. "$(dirname "$0")/../panels_can/can_lib.sh"
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d /tmp/keel-runscn.XXXXXX)
at_exit 'rm -rf "$tmp"'
j() { tail -n 1 "$1" | /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read()); print($2)"; }
"$keel" keygen "$tmp/keys.toml" --station 1:helm --station 2:ood >/dev/null
cat >"$tmp/live.toml" <<'TOML'
description = "live scenario test: station 1 takes the helm, orders rudder; station 2 is silenced"
vehicle = "config/vehicles/ssn.toml"
duration_s = 4
rate_hz = 50
[initial]
depth_m = 40
speed_mps = 5
rpm = 98
[[claims]]
t_s = 0.5
station = 1
claim = ["helmsman"]
[[claims]]
t_s = 0.5
station = 2
claim = ["ood"]
[[orders]]
t_s = 1.0
station = 1
role = "helmsman"
rudder_deg = 15
[[orders]]
t_s = 1.5
ordered_depth_m = 30
station = 2
role = "ood"
[[faults]]
t_s = 2.5
silence_station = 2
TOML
start=$(date +%s.%N)
"$keel" run --scenario "$tmp/live.toml" --crew-keys "$tmp/keys.toml" --no-realtime --no-dds --dis "127.0.0.1:$(free_udp_port)" \
  --log "$tmp/live.keellog" >"$tmp/live.out" 2>"$tmp/live.err"
rc=$?
wall=$(/usr/bin/python3 -c "import time; print(time.time() - $start)")
check "keel run --scenario exits 0 (rc $rc)" test "$rc" -eq 0
check "it names the scenario and says real clock" grep -q "keel: scenario $tmp/live.toml: live scenario test.*4 s on the real clock" "$tmp/live.err"
check "stops at duration_s: 200 ticks at 50 Hz ($(j "$tmp/live.out" 'd["ticks"]'))" test "$(j "$tmp/live.out" 'd["ticks"]')" -eq 200
check "on the real clock: took at least 3.9 s of wall time ($wall s)" /usr/bin/python3 -c "import sys; sys.exit(0 if $wall >= 3.9 else 1)"
check "station 1's signed rudder order applied" test "$(j "$tmp/live.out" 'd["crew"]["controls"]["rudder_deg"]')" = 15.0
check "station 2's ordered depth applied" test "$(j "$tmp/live.out" 'd["crew"]["controls"]["ordered_depth_m"]')" = 30.0
check "the fault silenced station 2: it lost the OOD role" test "$(j "$tmp/live.out" 'd["crew"]["holders"]["ood"]')" != 2
"$keel" batch --scenario "$tmp/live.toml" --crew-keys "$tmp/keys.toml" --quiet >"$tmp/batch.out" 2>"$tmp/batch.err"
check "live and batch runs of the file end with the same crew state" \
  test "$(j "$tmp/live.out" 'd["crew"]["holders"], d["crew"]["controls"]')" = "$(j "$tmp/batch.out" 'd["crew"]["holders"], d["crew"]["controls"]')"
"$keel" replay "$tmp/live.keellog" --quiet >"$tmp/replay.out" 2>"$tmp/replay.err"
check "keel replay of the live scenario exits 0" test $? -eq 0
check "keel replay gives the live state_hash" test "$(j "$tmp/live.out" 'd["state_hash"]')" = "$(j "$tmp/replay.out" 'd["state_hash"]')"
"$keel" run --scenario "$tmp/live.toml" --demo >/dev/null 2>"$tmp/both.err"
check "--scenario with --demo is a usage error (exit 2)" test $? -eq 2
exit $((fails > 0))
