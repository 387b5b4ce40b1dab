#!/usr/bin/env bash
# Bad files and damaged logs through the keel CLI (issue 15 items 2, 3, 4, 21):
#  - every file reader refuses what is not a regular file (/dev/zero, a named pipe, a
#    directory) and files over its size limit, at once, exit 3, saying which; before:
#    check-config /dev/zero read until memory ran out, a named pipe blocked ignoring SIGINT;
#  - `keel replay` of a log with a header and no records ends (before: never);
#  - a log cut short replays its complete ticks, says where and why it ends, the summary
#    says replay_partial (before: the whole log was refused);
#  - a tampered log (one tick's recorded hash changed, or one input byte) exits 4 naming
#    the first divergent tick.
# Every command runs under `timeout`: a hang is a failure (rc 124), never a stuck suite.
set -u
keel=${KEEL_BIN:?}/keel
root=${KEEL_ROOT:?}
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-hostile-files.XXXXXX)
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 27  # 13 refusals, 14 log checks
at_exit 'rm -rf "$tmp"'
T() { timeout -s KILL 30 "$@"; }
lastjson() { $py -c "import json,sys; d=json.loads(open(sys.argv[1]).read().strip().splitlines()[-1]); print($2)" "$1"; }

mkfifo "$tmp/fifo"
chmod 600 "$tmp/fifo"
mkdir "$tmp/dir"
truncate -s 17M "$tmp/huge.toml"  # sparse: 17 MiB of NULs, over the 16 MiB limit

# --- item 3: non-regular files and size limits, every reader ---------------------------
expect_refusal() {  # what rc-wanted pattern cmd...
  local what=$1 pattern=$2
  shift 2
  T "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if ((rc == 3)) && grep -q -- "$pattern" "$tmp/err"; then ok "$what: exit 3, '$pattern'"
  else not_ok "$what: exit 3 with '$pattern' (rc $rc)"; head -3 "$tmp/err" | sed 's/^/# /'; fi
}
expect_refusal "check-config /dev/zero" "/dev/zero: is a character device, not a regular file" \
  "$keel" check-config /dev/zero
expect_refusal "check-config on a named pipe (no writer)" "fifo: is a named pipe (FIFO), not a regular file" \
  "$keel" check-config "$tmp/fifo"
expect_refusal "run --vehicle DIRECTORY" "is a directory, not a regular file" \
  "$keel" run --no-dds --vehicle "$tmp/dir" --duration 1
expect_refusal "check-config on a 17 MiB file" "huge.toml: 17825792 bytes, over the 16777216-byte limit" \
  "$keel" check-config "$tmp/huge.toml"
expect_refusal "run --config /dev/zero" "is a character device, not a regular file" "$keel" run --config /dev/zero --duration 1
expect_refusal "run --vehicle FIFO" "is a named pipe (FIFO), not a regular file" "$keel" run --no-dds --vehicle "$tmp/fifo" --duration 1
expect_refusal "batch --scenario FIFO" "is a named pipe (FIFO), not a regular file" "$keel" batch --scenario "$tmp/fifo"
expect_refusal "run --crew-keys FIFO" "is a named pipe (FIFO), not a regular file" "$keel" run --no-dds --crew-keys "$tmp/fifo" --duration 1
expect_refusal "run --can-replay FIFO" "is a named pipe (FIFO), not a regular file" "$keel" run --no-dds --can-replay "$tmp/fifo" --duration 1
expect_refusal "replay FIFO" "is a named pipe (FIFO), not a regular file" "$keel" replay "$tmp/fifo"
expect_refusal "replay /dev/zero" "is a character device, not a regular file" "$keel" replay /dev/zero
expect_refusal "run --vehicle (17 MiB)" "over the 16777216-byte limit" "$keel" run --no-dds --vehicle "$tmp/huge.toml" --duration 1

# A named pipe with a writer that never stops (yes) must not be read either, and SIGINT
# still ends keel promptly while it waits for nothing.
(yes 'x = 1' >"$tmp/fifo" 2>/dev/null) &
writer=$!
expect_refusal "check-config on a named pipe with an endless writer" "is a named pipe" "$keel" check-config "$tmp/fifo"
kill "$writer" 2>/dev/null
exec 9<>"$tmp/fifo"; exec 9<&-  # unblock the writer's open if it is still waiting
wait "$writer" 2>/dev/null

# --- a log to damage: a scenario with orders (inputs in the log) --------------------------
T "$keel" batch --scenario "$root/config/scenarios/dive-and-surface.toml" --duration 35 --log "$tmp/good.log" \
  >"$tmp/good.json" 2>"$tmp/good.err"
check "batch --log writes a log (rc $?)" test -s "$tmp/good.log"
# The log's layout, read independently: header size, record offsets, tick-end hashes.
$py - "$tmp/good.log" >"$tmp/layout" <<'PY'
import struct, sys
d = open(sys.argv[1], 'rb').read()
cfg = struct.unpack_from('<I', d, 12)[0]
off = 16 + cfg
recs = []
while off < len(d):
    typ, kind, ch, _, size, tick = struct.unpack_from('<BBBBIQ', d, off)
    recs.append((off, typ, size, tick, d[off + 24:off + 24 + size]))
    off += 24 + size
ends = [r for r in recs if r[1] == 2]
inputs = [r for r in recs if r[1] == 1 and r[2] > 0]
# header bytes; the offset of a cut inside the record after tick-end #100; the hash after
# 101 ticks; an input record's payload offset and tick; a tick-end's hash offset and tick.
cut_rec = recs[recs.index(ends[100]) + 1]
print(16 + cfg, cut_rec[0] + 30, ends[100][4][:8][::-1].hex(), inputs[0][0] + 24, inputs[0][3],
      ends[150][0] + 24, ends[150][3], len(ends))
PY
read -r header_bytes cut_at hash101 input_at input_tick end_at end_tick nticks <"$tmp/layout"
check "the log has ticks and inputs ($nticks ticks, first input at tick $input_tick)" test "${nticks:-0}" -gt 150

# --- item 2: header, no records ---------------------------------------------------------
head -c "$header_bytes" "$tmp/good.log" >"$tmp/empty.log"
T "$keel" replay "$tmp/empty.log" --quiet >"$tmp/empty.json" 2>"$tmp/empty.err"
rc=$?
check "replay of a log with a header and no records ends, exit 0 (rc $rc)" test $rc -eq 0
check "... zero ticks, replay_partial, says the log ends without its end record" test \
  "$(lastjson "$tmp/empty.json" "d['ticks'], d['replay_partial']")" = "0 True" -a \
  -n "$(grep "ends after 0 ticks without its end record" "$tmp/empty.err")"

# --- item 4: cut short inside a record --------------------------------------------------
head -c "$cut_at" "$tmp/good.log" >"$tmp/cut.log"
T "$keel" replay "$tmp/cut.log" --quiet >"$tmp/cut.json" 2>"$tmp/cut.err"
rc=$?
check "replay of a log cut inside a record exits 0 (rc $rc)" test $rc -eq 0
got=$(lastjson "$tmp/cut.json" "d['ticks'], d['replay_partial'], d['replay_diverged'], d['state_hash']")
check "... replays the 101 complete ticks, partial, not diverged, hash of tick 100 ($got)" \
  test "$got" = "101 True False $hash101"
check "... says where and why the log ends" grep -q "offset $((cut_at - 30)): the log ends inside a record" "$tmp/cut.err"
check "... the summary carries the log's end" test -n "$(lastjson "$tmp/cut.json" "d['replay_log_end']" | grep 'cut short')"
head -c "$((cut_at - 20))" "$tmp/good.log" >"$tmp/cut-header.log"
T "$keel" replay "$tmp/cut-header.log" --quiet >"$tmp/cut2.json" 2>"$tmp/cut2.err"
check "a log cut inside a record header replays too, partial (rc $?)" \
  test "$(lastjson "$tmp/cut2.json" "d['ticks'], d['replay_partial']")" = "101 True"
T "$keel" replay "$tmp/good.log" --quiet >"$tmp/full.json" 2>/dev/null
check "the intact log replays whole, not partial (rc $?)" test "$(lastjson "$tmp/full.json" "d['replay_partial']")" = "False"

# --- item 21: tampered logs exit 4 -------------------------------------------------------
cp "$tmp/good.log" "$tmp/hash.log"
printf '\xff' | dd of="$tmp/hash.log" bs=1 seek="$end_at" conv=notrunc status=none
T "$keel" replay "$tmp/hash.log" --quiet >/dev/null 2>"$tmp/hash.err"
rc=$?
check "replay of a log with one tick hash changed exits 4 (rc $rc)" test $rc -eq 4
check "... naming tick $end_tick" grep -q "diverged from the recording at tick $end_tick" "$tmp/hash.err"
cp "$tmp/good.log" "$tmp/input.log"
$py - "$tmp/input.log" "$input_at" <<'PY'
import sys
p, at = sys.argv[1], int(sys.argv[2])
d = bytearray(open(p, 'rb').read())
d[at] ^= 0x01
open(p, 'wb').write(d)
PY
T "$keel" replay "$tmp/input.log" --quiet >/dev/null 2>"$tmp/input.err"
rc=$?
check "replay of a log with one input byte changed exits 4 (rc $rc)" test $rc -eq 4
check "... diverging at the input's tick $input_tick" grep -q "at tick $input_tick\$" "$tmp/input.err"
exit $((fails > 0))
