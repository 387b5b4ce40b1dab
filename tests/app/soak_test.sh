#!/usr/bin/env bash
# Issue 16 item 12 (scale): a soak with seeded random crew input and 1,000 remote entities.
# tools/soak/gen_scenario.py writes the scenario (same seed, same file): a random order every
# 30..300 s (hand helm, autohelm courses/depths/speeds, periscope up and down, marks) and
# 1,000 scenario contacts entering the DIS table as Entity State PDUs, dead-reckoned every tick
# and seen by sonar and periscope. `make test` soaks SOAK_HOURS (default 0.5) simulated hours
# at 50 Hz; `make soak` runs the issue's 24 hours (about 10 CPU minutes here). Checks:
# batch --check passes; no allocation or free after freeze; all 1,000 contacts listed at the
# end; every CSV value finite and no fault; the input log replays to the same state hash.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
plan 6  # 3 shell checks, 3 from the summary and CSV block
keel=${KEEL_BIN:?}/keel
root=${KEEL_ROOT:?}
hours=${SOAK_HOURS:-0.5}
seed=${SOAK_SEED:-20261222}
tmp=$(mktemp -d /tmp/keel-soak.XXXXXX)
at_exit 'rm -rf "$tmp"'
"$root/tools/soak/gen_scenario.py" --seed "$seed" --hours "$hours" --contacts 1000 >"$tmp/soak.toml"
start=$(date +%s)
(cd "$root" && "$keel" batch --scenario "$tmp/soak.toml" --check --out "$tmp/soak.csv" --log "$tmp/soak.keellog" \
  --quiet >"$tmp/sum.txt" 2>"$tmp/err")
rc=$?
wall=$(($(date +%s) - start))
check "keel batch --check: $hours h at 50 Hz, 1,000 contacts, seed $seed passes (rc $rc, ${wall} s wall$( ((rc)) && grep -m3 FAIL "$tmp/sum.txt" | tr '\n' ' '))" \
  test $rc -eq 0
grep '^{' "$tmp/sum.txt" | tail -1 >"$tmp/sum.json"
tap_run /usr/bin/python3 - "$tmp/sum.json" "$tmp/soak.csv" <<'PY'
import csv, json, math, sys
s = json.loads(open(sys.argv[1]).read())
print(("ok - " if s["allocs_after_freeze"] == 0 and s["frees_after_freeze"] == 0 else "not ok - ") +
      "no allocation after freeze over %d ticks (%d allocs, %d frees)" % (s["ticks"], s["allocs_after_freeze"], s["frees_after_freeze"]))
print(("ok - " if s["dis_remote_entities"] == 1000 else "not ok - ") +
      "all 1,000 contacts are in the DIS table at the end (%d)" % s["dis_remote_entities"])
rows = list(csv.DictReader(open(sys.argv[2])))
bad = [(r["t_s"], k) for r in rows for k, v in r.items() if not math.isfinite(float(v))]
faults = sum(1 for r in rows if r["fault"] != "0")
print(("ok - " if rows and not bad and faults == 0 and not s["vehicle"]["fault"] else "not ok - ") +
      "every CSV value finite, no fault (%d rows, %d non-finite, %d fault rows; first %s)" % (len(rows), len(bad), faults, bad[:1]))
PY
want=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_hash"])' "$tmp/sum.json" 2>/dev/null)
(cd "$root" && "$keel" replay "$tmp/soak.keellog" --quiet >"$tmp/replay.json" 2>"$tmp/rerr")
rc=$?
got=$(grep '^{' "$tmp/replay.json" | tail -1 | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["state_hash"])' 2>/dev/null)
check "keel replay of the soak's log exits 0 (rc $rc $(head -c 200 "$tmp/rerr" | tr '\n' ' '))" test $rc -eq 0
check "the replay's state hash is the run's ($got vs $want)" test -n "$want" -a "$got" = "$want"
exit $((fails > 0))
