#!/usr/bin/env bash
# The README's CAN catalogue is generated from the DBC (tools/dbc-table): it must match it;
# the documents the README points to exist.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
root=${KEEL_ROOT:?}
plan $((2 + $(grep -oE 'docs/[a-z0-9/_-]+\.md' "$root/README.md" | sort -u | wc -l)))
# The exit code is taken before the message is built: a command substitution in the
# message would reset $? (this check could not fail while it read $? there).
"$root/tools/dbc-table" --check "$root/README.md" 2>"${TMPDIR:-/tmp}/readme-test.$$"
rc=$?
check "README's CAN table matches panels_can/keel_consoles.dbc ($(cat "${TMPDIR:-/tmp}/readme-test.$$"))" test "$rc" -eq 0
rm -f "${TMPDIR:-/tmp}/readme-test.$$"
check "README's CAN table lists every DBC message" \
  test "$(grep -c '^| 0x' "$root/README.md")" -eq "$(grep -c '^BO_ ' "$root/panels_can/keel_consoles.dbc")"
for f in $(grep -oE 'docs/[a-z0-9/_-]+\.md' "$root/README.md" | sort -u); do
  check "README points to $f, which exists" test -f "$root/$f"
done
exit $((fails > 0))
