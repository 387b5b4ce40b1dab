#!/usr/bin/env bash
# Error messages of the keel CLI name the right place once (issue 15 items 13 and 15).
# Each check failed on main before the fix (said in the commit):
#  - an override (--no-dds, --rate) moved a --config error to the merged text's line, or hid
#    a broken value (rate_hz = "fast" under --rate 20);
#  - key-file and candump errors said their location twice (k.toml:0: k.toml:5: ...);
#  - check-config read a key file, or a crew file without heartbeat_timeout_s, as a run
#    configuration ("format: unknown key");
#  - a directory named as a crew file, sensors file or key file did not say so;
#  - an all-zero key, two stations sharing a key and a key file with no station were accepted.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 32
keel=${KEEL_BIN:?}/keel
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$tmp" || bail "cannot enter $tmp"
export HOME=$tmp  # no personal key file

# expect NAME RC PATTERN [NOT-PATTERN] -- keel ARGS...: exit code RC, stderr matches
# PATTERN (grep -E) and, when given, not NOT-PATTERN.
expect() {
  local name=$1 want=$2 pat=$3 notpat=$4
  shift 5
  "$keel" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  check "$name: exit $want (got $rc)" test "$rc" -eq "$want"
  if grep -qE -- "$pat" "$tmp/err" && { [[ -z $notpat ]] || ! grep -qE -- "$notpat" "$tmp/err"; }; then
    ok "$name: says '$pat'"
  else
    nok "$name: says '$pat' (stderr: $(head -3 "$tmp/err" | tr '\n' '|'))"
  fi
}

printf '# a comment\n\n[kernel]\nrate_hz = 100\n\n[dds]\nenabled = true\nbogus = 3\n' >bad_key.toml
expect "--no-dds keeps the file's line" 3 '^bad_key\.toml:8: dds\.bogus: unknown key' ':2: ' \
  -- run --config bad_key.toml --no-dds --duration 0.1
expect "no override: the same line" 3 '^bad_key\.toml:8: dds\.bogus: unknown key' '' \
  -- run --config bad_key.toml --duration 0.1
printf '[kernel]\n\n\nrate_hz = "fast"\n' >fast.toml
expect "--rate 20 does not hide rate_hz = \"fast\"" 3 '^fast\.toml:4: kernel\.rate_hz: must be a number' '' \
  -- run --config fast.toml --rate 20 --no-dds --duration 0.1

printf 'format = "keel-crew-keys-1"\n\n[[station]]\nid = 1\nkey = "zz"\n' >k.toml
chmod 600 k.toml
expect "a key-file error names its place once" 3 '^k\.toml:5: station\[0\]\.key: not an AES-128 key' 'k\.toml:0:' \
  -- run --no-dds --crew-keys k.toml --duration 0.1
expect "check-config reads a key file as a key file" 3 '^k\.toml:5: station\[0\]\.key' 'unknown key' \
  -- check-config k.toml
printf '(0.000000) can0 123#00\n(x) can0 1\n' >c.log
expect "a candump error names its place once" 3 '^c\.log:2: timestamp' 'c\.log:0:' \
  -- run --no-dds --can-replay c.log --duration 0.1

printf 'keys = "none.toml"\nbench_mode = false\n' >crew.toml
"$keel" check-config crew.toml >"$tmp/out" 2>"$tmp/err"
check "check-config reads a crew file without heartbeat_timeout_s as a crew file (exit $?)" \
  grep -q '^crew\.toml: ok' "$tmp/out"
printf 'keys = "none.toml"\nbench_mode = 3\n' >crew-bad.toml
expect "... and checks its keys" 3 '^crew-bad\.toml:2: bench_mode' 'unknown key' -- check-config crew-bad.toml

mkdir -p adir
printf '[crew]\nfile = "adir"\n' >crew-dir.toml
expect "a directory as the crew file says so" 3 "crew-dir\.toml:2: crew\.file: cannot read crew configuration 'adir': is a directory" '' \
  -- run --config crew-dir.toml --no-dds --duration 0.1
printf '[sensors]\nfile = "adir"\n' >sensors-dir.toml
expect "a directory as the sensors file says so" 3 'cannot read sensors file: is a directory' '' \
  -- check-config sensors-dir.toml
expect "a directory as the key file says so" 3 '^adir: is a directory, not a regular file' 'permissions' \
  -- run --no-dds --crew-keys adir --duration 0.1

printf 'format = "keel-crew-keys-1"\n' >empty.toml
chmod 600 empty.toml
expect "a key file with no station is refused (check-config)" 3 'no \[\[station\]\] admits no console' '' \
  -- check-config empty.toml
expect "... and by the loader" 3 'no \[\[station\]\] admits no console' '' \
  -- run --no-dds --crew-keys empty.toml --duration 0.1
printf 'format = "keel-crew-keys-1"\n[[station]]\nid = 1\nkey = "00000000000000000000000000000000"\n' >zero.toml
chmod 600 zero.toml
expect "an all-zero key is refused (check-config)" 3 '^zero\.toml:4: station\[0\]\.key: a weak key' '' \
  -- check-config zero.toml
expect "... and by the loader" 3 '^zero\.toml:4: station\[0\]\.key: a weak key' '' \
  -- run --no-dds --crew-keys zero.toml --duration 0.1
printf 'format = "keel-crew-keys-1"\n[[station]]\nid = 1\nkey = "00112233445566778899aabbccddeeff"\n[[station]]\nid = 2\nkey = "00112233445566778899AABBCCDDEEFF"\n' >shared.toml
chmod 600 shared.toml
expect "two stations sharing a key are refused" 3 '^shared\.toml:7: station\[1\]\.key: the same key as station 1' '' \
  -- check-config shared.toml

"$keel" keygen good.toml --station 1:a --station 2:b >/dev/null 2>"$tmp/err"
"$keel" check-config good.toml >"$tmp/out" 2>>"$tmp/err"
check "keel keygen writes a key file check-config accepts ($(tr '\n' ' ' <"$tmp/err"))" grep -q '^good\.toml: ok' "$tmp/out"
