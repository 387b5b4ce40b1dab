#!/usr/bin/env bash
# Fault: DDS peers gone (issue 16 item 11). `keel run` (50 Hz, DDS on) with a network panel
# (keel-panel, station 2) holding the helm over DDS, and two monitors (keel-listen on
# health and master_state). The panel is killed (SIGKILL: no goodbye), then the health
# monitor too. Asserted: the panel's heartbeats stop, so one heartbeat timeout later the
# station is lost: the console-lost alarm and the autohelm (holder 254) on the master state;
# a monitor that joins after the losses gets samples at once (Keel keeps publishing: no
# write error, no ring drop); the kernel keeps its deadline; the input log replays to the
# same hash (the panel's inputs up to its loss included).
. "$(dirname "${BASH_SOURCE[0]}")/fault_lib.sh"
fault_enter_netns true "$@"
plan 11
T=$FAULT_TMP
fault_config "$T/keel.toml"
"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 2:panel >/dev/null || bail "keel keygen"
fault_start master "$KEEL_BIN/keel-listen" --topic master_state --timeout 60
fault_start health "$KEEL_BIN/keel-listen" --topic health --timeout 60
hp=$FAULT_PID
fault_start keel "$KEEL_BIN/keel" run --config "$T/keel.toml" --dds --duration 20 --crew-keys "$T/keys.toml" --log "$T/run.log"
kp=$FAULT_PID
fault_start panel "$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --station 2 --claim helmsman --role helmsman \
  --set rudder_deg=5 --heartbeat-for 60 --wait 30
pp=$FAULT_PID
wait_for 40 json_lines_match "$T/master.out" 'm["holder"][0] == 2' ||
  bail "the panel never held the helm (master state): $(tail -2 "$T/panel.err") $(tail -2 "$T/keel.err")"
ok "the network panel (station 2) holds the helm over DDS"
wait_for 20 json_lines_match "$T/health.out" '"overruns" in m' || bail "no health sample"
kill -KILL "$pp"
wait "$pp" 2>/dev/null
mark=$(wc -l <"$T/master.out")
check "the panel gone: console-lost alarm and the autohelm on the master state" \
  wait_for 20 json_lines_match "$T/master.out" 'm["alarms"] & 1 and m["holder"][0] == 254 and m["stations"][1]["lost"] == 1'
kill -KILL "$hp"
wait "$hp" 2>/dev/null
# A monitor joining after both losses: the transient-local sample at once, then new ones.
fault_start late "$KEEL_BIN/keel-listen" --topic health --count 3 --timeout 20
lp=$FAULT_PID
wait "$lp"
check "a monitor joining after the losses gets health samples ($(wc -l <"$T/late.out") lines)" lines_at_least "$T/late.out" 3
check "keel still runs after its DDS peers went" kill -0 "$kp"
wait "$kp"
rc=$?
check "keel run ends normally (rc $rc)" test $rc -eq 0
judge_deadline "$T/keel.out" 1000
tap_run $FAULT_PY - "$T/keel.out" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
ok = lambda c, w: print(("ok - " if c else "not ok - ") + w)
c, d = s.get("crew", {}), s.get("dds", {})
ok(c.get("stations_lost") == 1 and c.get("holders", {}).get("helmsman") == "autohelm",
   "summary: one station lost (%s), the helm with the autohelm (%s)" % (c.get("stations_lost"), c.get("holders")))
drops = sum(t.get("ring_dropped", 0) for t in d.get("topics", {}).values())
ok(d.get("write_errors") == 0 and drops == 0 and d.get("control_received", 0) >= 2,
   "DDS: no write error (%s), no ring drop (%d), the panel's %s inputs taken" % (d.get("write_errors"), drops, d.get("control_received")))
PY
judge_replay "$T/run.log" "$T/keel.out"
