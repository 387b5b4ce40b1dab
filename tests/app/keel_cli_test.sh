#!/usr/bin/env bash
# The keel CLI end to end: exit codes, error lines, status line, summary, replay, signals.
set -u
keel=${KEEL_BIN:?}/keel
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 55
tmp=$(mktemp -d /tmp/keel-cli.XXXXXX)
at_exit 'rm -rf "$tmp"'
json() { /usr/bin/python3 -c "import json,sys; d=json.loads(sys.stdin.read().strip().splitlines()[-1]); print($1)"; }

# --help everywhere
"$keel" --help >/dev/null; check "keel --help exits 0" test $? -eq 0
for sub in run batch replay check-config; do
  "$keel" $sub --help >"$tmp/help" 2>&1; rc=$?
  check "keel $sub --help exits 0 and describes it" test $rc -eq 0 -a -s "$tmp/help"
done

# usage errors: exit 2 with one clear line
"$keel" run --rate 5 >"$tmp/out" 2>"$tmp/err"; rc=$?
check "bad --rate exits 2" test $rc -eq 2
check "bad --rate names the option and the range" grep -q -- "--rate.*10.*1000" "$tmp/err"
check "bad --rate is one line" test "$(wc -l <"$tmp/err")" -eq 1
"$keel" frobnicate >/dev/null 2>"$tmp/err"; check "unknown subcommand exits 2" test $? -eq 2
"$keel" run --duration -3 >/dev/null 2>"$tmp/err"; check "negative duration exits 2" test $? -eq 2

# configuration errors: exit 3, file:line: key
printf '[kernel]\nrate_hz = 5000\n' >"$tmp/bad.toml"
"$keel" run --config "$tmp/bad.toml" --duration 1 >/dev/null 2>"$tmp/err"; rc=$?
check "out-of-range config value exits 3" test $rc -eq 3
check "config error names file:line: key" grep -q "$tmp/bad.toml:2: kernel.rate_hz: 5000 is out of range" "$tmp/err"
printf '[kernel]\nrate_hz = 50\nspeed_of_light = 3\n' >"$tmp/unknown.toml"
"$keel" check-config "$tmp/unknown.toml" >/dev/null 2>"$tmp/err"; rc=$?
check "check-config: unknown key exits 3 naming it" test $rc -eq 3 -a -n "$(grep "unknown.toml:3: kernel.speed_of_light: unknown key" "$tmp/err")"
"$keel" check-config "${KEEL_ROOT:?}/config/keel.toml" >/dev/null 2>&1; check "check-config accepts the shipped config" test $? -eq 0
# The data files a vehicle names (weapons, missions, sensors) are checked by their kind, not
# read as a run configuration full of unknown keys.
"$keel" check-config "$KEEL_ROOT"/config/weapons/*.toml "$KEEL_ROOT"/config/missions/*.toml \
  "$KEEL_ROOT"/config/sensors/sonar.toml >"$tmp/out" 2>"$tmp/err"
check "check-config accepts the shipped weapon, mission and sensors files ($(head -c 200 "$tmp/err" | tr "\n" " "))" \
  test $? -eq 0 -a "$(grep -c ': ok$' "$tmp/out")" -eq "$(ls "$KEEL_ROOT"/config/weapons/*.toml "$KEEL_ROOT"/config/missions/*.toml | wc -l | awk '{print $1 + 1}')"
sed 's/^lethal_radius = { value = [0-9.]*/lethal_radius = { value = 9000/' "$KEEL_ROOT/config/weapons/heavyweight-torpedo.toml" >"$tmp/torp.toml"
"$keel" check-config "$tmp/torp.toml" >/dev/null 2>"$tmp/err"; rc=$?
check "check-config: a torpedo file's out-of-range lethal radius exits 3 naming file:line ($(head -c 200 "$tmp/err" | tr "\n" " "))" \
  test $rc -eq 3 -a -n "$(grep -E "torp.toml:[0-9]+: torpedo.lethal_radius" "$tmp/err")"
sed 's/^seeker_range = /seeker_rnage = /' "$KEEL_ROOT/config/weapons/harpoon.toml" >"$tmp/harpoon.toml"
"$keel" check-config "$tmp/harpoon.toml" >/dev/null 2>"$tmp/err"; rc=$?
check "check-config: a misspelt Harpoon key exits 3 naming it ($(head -c 200 "$tmp/err" | tr "\n" " "))" \
  test $rc -eq 3 -a -n "$(grep -E "harpoon.toml:[0-9]+: missile.seeker_rnage: unknown key" "$tmp/err")"
sed '0,/^lat_deg = .*/s//lat_deg = 95.0/' "$KEEL_ROOT/config/missions/strike-1.toml" >"$tmp/mission.toml"
"$keel" check-config "$tmp/mission.toml" >/dev/null 2>"$tmp/err"; rc=$?
check "check-config: a mission waypoint at latitude 95 exits 3 naming file:line ($(head -c 200 "$tmp/err" | tr "\n" " "))" \
  test $rc -eq 3 -a -n "$(grep -E "mission.toml:[0-9]+: waypoints.*lat_deg" "$tmp/err")"
printf 'not a log' >"$tmp/garbage.log"
"$keel" replay "$tmp/garbage.log" >/dev/null 2>"$tmp/err"; rc=$?
check "replay of a non-log exits 3 with the reason" test $rc -eq 3 -a -n "$(grep "bad magic" "$tmp/err")"

# the acceptance run: 10 s at 100 Hz
"$keel" run --duration 10 --rate 100 >"$tmp/out" 2>"$tmp/err"; rc=$?
check "run --duration 10 --rate 100 exits 0" test $rc -eq 0
ticks=$(json 'd["ticks"]' <"$tmp/out")
check "ticks >= 999 (got $ticks)" test "$ticks" -ge 999
check "allocs_after_freeze = 0" test "$(json 'd["allocs_after_freeze"]' <"$tmp/out")" -eq 0
check "frees_after_freeze = 0" test "$(json 'd["frees_after_freeze"]' <"$tmp/out")" -eq 0
for f in ticks sim_time_s rate_hz overruns max_lateness_us max_tick_us max_tick_cpu_us allocs_after_freeze inputs max_inputs_per_tick rejected state_hash; do
  check "summary has $f" test "$(json "'$f' in d" <"$tmp/out")" = True
done
status_lines=$(grep -c '^keel: tick ' "$tmp/err")
check "status line about once a second ($status_lines lines)" test "$status_lines" -ge 9 -a "$status_lines" -le 13
last_late=$(grep '^keel: tick ' "$tmp/err" | tail -n 1 | sed -E 's/.*max_lateness ([0-9]+)us.*/\1/')
sum_late=$(json 'd["max_lateness_us"]' <"$tmp/out")
check "status line showed the summary's max_lateness_us ($last_late = $sum_late)" test "$last_late" = "$sum_late"

# --quiet silences the status line
"$keel" run --duration 1.5 --quiet >"$tmp/out" 2>"$tmp/err"
check "--quiet prints no status line" test -z "$(grep '^keel: tick ' "$tmp/err")"

# record and replay
"$keel" run --duration 5 --quiet --log "$tmp/run.log" >"$tmp/live" 2>/dev/null; rc=$?
check "run --log exits 0" test $rc -eq 0
"$keel" replay "$tmp/run.log" --quiet >"$tmp/replay" 2>"$tmp/err"; rc=$?
check "replay exits 0" test $rc -eq 0
live_hash=$(json 'd["state_hash"]' <"$tmp/live")
replay_hash=$(json 'd["state_hash"]' <"$tmp/replay")
check "replay state_hash equals the live run's ($live_hash)" test -n "$live_hash" -a "$live_hash" = "$replay_hash"
check "replay checked every tick" test "$(json 'd["replay_checked_ticks"]' <"$tmp/replay")" -eq "$(json 'd["ticks"]' <"$tmp/live")"

# batch runs on the simulated clock, faster than real time
start=$(date +%s%N)
"$keel" batch --duration 60 --quiet >"$tmp/batch" 2>/dev/null; rc=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
check "batch 60 s runs faster than real time (${ms} ms)" test $rc -eq 0 -a $ms -lt 30000
check "batch ran 3000 ticks" test "$(json 'd["ticks"]' <"$tmp/batch")" -eq 3000
check "batch: the realtime object is present (not requested) and CPU per phase is reported" \
  test "$(json 'd["realtime"]["requested"] is False and d["phase_cpu"]["step"]["mean_us"] > 0 and d["cpu_sampled_ticks"] == 47' <"$tmp/batch")" = True
check "run: resident memory and start-up time in the summary ($(json 'd["rss_mb"], d["startup_ms"]' <"$tmp/out"))" \
  test "$(json 'd["rss_mb"] > 0 and d["peak_rss_mb"] >= d["rss_mb"] and d["startup_ms"] > 0' <"$tmp/out")" = True

# SIGINT and SIGTERM stop cleanly with a summary; the threads are named (top -H, perf).
threads() { cat /proc/"$1"/task/*/comm 2>/dev/null | sort -u | tr '\n' ' '; }
for sig in INT TERM; do
  "$keel" run --quiet >"$tmp/sig" 2>&1 &
  pid=$!
  for _ in $(seq 600); do [[ $(threads $pid) == *keel-kernel* ]] && break; sleep 0.05; done  # until it ticks
  if [[ $sig == INT ]]; then
    names=$(threads $pid)
    check "threads are named: $names" bash -c 'for t in keel-kernel keel-dis-rx keel-dis-tx keel-dds-pub keel-dds-sub; do [[ " $0 " == *" $t "* ]] || exit 1; done' "$names"
  fi
  kill -$sig $pid
  wait $pid; rc=$?
  check "SIG$sig stops keel run cleanly (exit $rc) with a summary" test $rc -eq 0 -a "$(json '"ticks" in d' <"$tmp/sig")" = True
done

# real-time set-up: granted as root here; refused for an unprivileged user, with one warning
if [[ $(id -u) -eq 0 ]] && command -v setpriv >/dev/null; then
  cp "$keel" "$tmp/keel-nobody" && chmod 755 "$tmp" "$tmp/keel-nobody"
  (cd "$tmp" && setpriv --reuid=65534 --regid=65534 --clear-groups ./keel-nobody run --duration 0.5 --quiet) >"$tmp/out" 2>"$tmp/err"; rc=$?
  check "unprivileged run still exits 0" test $rc -eq 0
  check "unprivileged run prints exactly one real-time warning" test "$(grep -c 'real-time set-up not permitted' "$tmp/err")" -eq 1
  check "the warning names what was refused" grep -q "SCHED_FIFO priority 50: Operation not permitted" "$tmp/err"
  check "the summary reports fifo=false" test "$(json 'd["realtime"]["fifo"]' <"$tmp/out")" = False
else
  for _ in 1 2 3 4; do skip "the unprivileged real-time checks need root and setpriv"; done
fi

# host services that delay wake-ups: DAMON sampling physical memory is reported (one warning
# line, realtime.host_interference) exactly when this host runs it (read from sysfs here)
damon_on=0
for k in /sys/kernel/mm/damon/admin/kdamonds/[0-9]*; do
  [[ $(cat "$k/state" 2>/dev/null) == on ]] || continue
  for c in "$k"/contexts/[0-9]*; do [[ $(cat "$c/operations" 2>/dev/null) == paddr ]] && damon_on=$((damon_on + 1)); done
done
"$keel" run --duration 0.3 --quiet --no-dds --dis 127.0.0.1:3099 >"$tmp/out" 2>"$tmp/err"
check "keel run reports $damon_on DAMON kdamond(s) sampling physical memory in realtime.host_interference" \
  test "$(json 'sum("DAMON" in x for x in d["realtime"]["host_interference"])' <"$tmp/out")" -eq "$damon_on"
if ((damon_on > 0)); then
  check "and warns once, naming DAMON and the page that says what to do" \
    test "$(grep -c 'host services delay real-time wake-ups (DAMON kdamond .*docs/realtime-host.md' "$tmp/err")" -eq 1
else
  check "and does not warn" test "$(grep -c 'host services delay' "$tmp/err")" -eq 0
fi
