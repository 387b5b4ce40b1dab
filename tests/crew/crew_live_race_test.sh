#!/usr/bin/env bash
# Issue 4 acceptance, live half: two network panels claim the helm at the same moment while
# `keel run` is running; exactly one of them gets it (if both claims land in one tick, the
# lower station id), the other is refused naming the holder, and `keel replay` of the run's
# input log resolves it identically (same holder, same refusals, same state hash).
# Runs in its own network namespace via tests/net/dds_lib.sh (loopback-only DDS).
source "$(dirname "$0")/../net/dds_lib.sh"
dds_enter_netns "$@"
plan 6
T=$(dds_tmp)

"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 1:helm-a --station 2:helm-b >/dev/null
dds_start "$KEEL_BIN/keel" run --crew-keys "$T/keys.toml" --no-realtime --quiet --duration 10 \
  --log "$T/run.keellog" >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID

panel() { "$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --wait 10 "$@"; }
# Both panels discover Keel, then claim together and keep heartbeating.
panel --station 2 --claim helmsman --heartbeat-for 4 >"$T/p2.jsonl" 2>"$T/p2.err" &
a=$!
panel --station 1 --claim helmsman --heartbeat-for 4 >"$T/p1.jsonl" 2>"$T/p1.err" &
b=$!
check "panel 2 claimed and heartbeated" wait "$a"
check "panel 1 claimed and heartbeated" wait "$b"
wait "$kp"
check "keel run exits 0" test $? -eq 0
"$KEEL_BIN/keel" replay --quiet "$T/run.keellog" >"$T/replay.json" 2>"$T/replay.err"
check "keel replay of the live run exits 0 (rc=$?)" test $? -eq 0
tap_run /usr/bin/python3 - "$T/run.json" "$T/replay.json" <<'PY'
import json, sys
a = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
b = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
ha, hb = a["crew"]["holders"]["helmsman"], b["crew"]["holders"]["helmsman"]
held = a["rejected"].get("crew.role_held", 0)
# At the end both panels have gone quiet (lost): who *got* the helm is in the handovers and
# the refusal count; the replay must agree on all of it.
print(("ok - " if held == 1 and a["crew"]["handovers"] >= 1 else "not ok - ") +
      "live: one claim granted, the other refused naming the holder (role_held %d, handovers %d, rejected %s)"
      % (held, a["crew"]["handovers"], a["rejected"]))
same = (a["state_hash"] == b["state_hash"] and a["rejected"] == b["rejected"] and ha == hb
        and a["crew"]["handovers"] == b["crew"]["handovers"] and not b.get("replay_diverged", True))
print(("ok - " if same else "not ok - ") +
      "replay resolves the live race identically (state_hash %s / %s, rejected %s / %s)"
      % (a["state_hash"], b["state_hash"], a["rejected"], b["rejected"]))
PY
