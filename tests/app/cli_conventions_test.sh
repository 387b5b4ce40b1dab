#!/usr/bin/env bash
# CLI conventions (issue 13, Deliver 6; app/cli.hpp): every executable in build/bin and the
# scripts in tools/ answer --help (exit 0, the exit codes documented) and --version (exit 0,
# "NAME REVISION", the git revision the binary was built from, the same for all); a bad
# option is one line on stderr naming the tool (and what is wrong), exit 2.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
bin=${KEEL_BIN:?}
root=${KEEL_ROOT:?}
exes=()
for exe in "$bin"/*; do [[ -f $exe && -x $exe ]] && exes+=("$exe"); done
fuzz=0
[[ -x $bin/dis-fuzz ]] && fuzz=1
# Six checks per executable (four for dis-fuzz), two over all, three per tools/ script.
plan $((6 * ${#exes[@]} - 2 * fuzz + 2 + 3 * 2))
tmp=$(mktemp -d /tmp/keel-cli-conv.XXXXXX)
at_exit 'rm -rf "$tmp"'
rev=$(git -C "$root" describe --always 2>/dev/null || echo unknown)
n=0
revs=()
for exe in "${exes[@]}"; do
  name=$(basename "$exe")
  n=$((n + 1))
  timeout 20 "$exe" --help >"$tmp/help" 2>&1
  rc=$?
  check "$name --help exits 0 (rc $rc)" test "$rc" -eq 0
  check "$name --help documents the exit codes" grep -q "Exit codes: 0 ok" "$tmp/help"
  timeout 20 "$exe" --version >"$tmp/ver" 2>&1
  rc=$?
  v=$(head -n 1 "$tmp/ver")
  check "$name --version exits 0 with 'NAME REVISION' ($v)" test "$rc" -eq 0 -a "$(wc -l <"$tmp/ver")" -eq 1
  check "$name --version names the build's git revision ($rev)" test "${v#"$name $rev"}" != "$v"
  revs+=("${v#"$name "}")
  case $name in
    dis-fuzz) continue ;;  # its arguments are input files
  esac
  timeout 20 "$exe" --no-such-option </dev/null >"$tmp/out" 2>"$tmp/err"
  rc=$?
  check "$name --no-such-option exits 2 (rc $rc)" test "$rc" -eq 2
  check "$name: the error is one line naming the tool ($(head -c 160 "$tmp/err"))" \
    test "$(wc -l <"$tmp/err")" -eq 1 -a -n "$(grep -E "(^|/)$name: " "$tmp/err")"
done
check "checked every executable in build/bin ($n)" test "$n" -ge 8
check "one revision for every executable" test "$(printf '%s\n' "${revs[@]}" | sort -u | wc -l)" -eq 1
for s in plot dbc-table; do
  "$root/tools/$s" --help >"$tmp/help" 2>&1
  check "tools/$s --help exits 0 and documents the exit codes" test $? -eq 0 -a -n "$(grep "Exit codes: 0 ok" "$tmp/help")"
  "$root/tools/$s" --version >/dev/null 2>&1
  check "tools/$s --version exits 0" test $? -eq 0
  "$root/tools/$s" --no-such-option >/dev/null 2>"$tmp/err"
  check "tools/$s --no-such-option exits 2" test $? -eq 2
done
exit $((fails > 0))
