#!/usr/bin/env bash
# tools/vm/run.sh's contract, judged from the host (TAP): the script's exit status comes back,
# its stdout and stderr are streamed, arguments arrive unchanged (spaces, $, quotes), the
# caller's KEEL_* environment and cwd are passed, and a hung script is killed by --timeout
# with exit status 124 and the console tail on stderr.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
run=$root/tools/vm/run.sh
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 8
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'

# 1. status, streams, arguments, environment, cwd (one boot)
# shellcheck disable=SC2016  # expanded inside the VM
(cd "$root/tools" && KEEL_CONTRACT_PROBE='x y' "$run" --timeout 240 bash -c \
  'printf "args:"; printf "[%s]" "$@"; echo; echo "env:$KEEL_CONTRACT_PROBE in_vm:$KEEL_IN_VM"; echo "cwd:$PWD"; echo "to-stderr" >&2; exit 7' \
  arg0 "a b" 'c$d' "e'f") >"$tmp/out" 2>"$tmp/err"
rc=$?
cat "$tmp/out"
if ((rc == 7)); then ok "the script's exit status 7 comes back from run.sh"; else nok "exit status: got $rc, want 7"; fi
if grep -qxF "args:[a b][c\$d][e'f]" "$tmp/out"; then ok "arguments arrive unchanged"; else nok "arguments: $(grep '^args:' "$tmp/out")"; fi
if grep -qx 'env:x y in_vm:1' "$tmp/out"; then ok "KEEL_* environment passed, KEEL_IN_VM=1"; else nok "environment: $(grep '^env:' "$tmp/out")"; fi
if grep -qx "cwd:$root/tools" "$tmp/out"; then ok "the script starts in the caller's cwd"; else nok "cwd: $(grep '^cwd:' "$tmp/out")"; fi
if grep -qx 'to-stderr' "$tmp/out"; then ok "the script's stderr is streamed too"; else nok "stderr line missing from the output"; fi
if grep -q '^# keel-vm: guest ready after' "$tmp/err" && grep -q 'exited with status 7' "$tmp/err" &&
  grep -q 'VM console tail' "$tmp/err"; then
  ok "a failing script gets the boot line and the console tail on stderr"
else
  nok "stderr of a failing run: $(head -c 600 "$tmp/err")"
fi

# 2. a hung script: the hard timeout kills qemu
start=$SECONDS
"$run" --timeout 30 sleep 3600 >"$tmp/out2" 2>"$tmp/err2"
rc=$?
took=$((SECONDS - start))
if ((rc == 124 && took < 75)); then
  ok "a hung script is killed by --timeout 30 (exit 124 after ${took}s)"
else
  nok "hung script: exit $rc after ${took}s (want 124, < 75 s)"
  cat "$tmp/err2"
fi
if grep -q 'timeout: the VM did not finish within 30s' "$tmp/err2" && grep -q 'VM console tail' "$tmp/err2"; then
  ok "the timeout is reported with the console tail"
else
  nok "timeout report: $(head -c 600 "$tmp/err2")"
fi
