#!/usr/bin/env bash
# Issue 15, item 6: a flood of forged ControlInput samples (tens of thousands a second,
# signed with a wrong key, claiming the real panel's own station) must not starve the
# real panel: it keeps the helm throughout (never the autohelm), the forged order is never
# applied, every forged sample that reached Keel is either refused by crew (crew.bad_mac)
# or counted as dropped beyond its publisher's share, and the panel's heartbeats keep a
# margin: no silence between two of them longer than half the 1 s heartbeat timeout, none
# later than that from written to taken.
# Before the first fix (keep-last 16 shared by every writer, one ring for all) the flood
# overwrote the panel's heartbeats in the reader's history: the helm fell to the autohelm.
# With keep-all alone the flood kept the history full and the panel's samples waited for
# room and a resend: up to 1.2 s late, 0.73 s of silence (the margin checks fail there).
# Waits on conditions (master state samples, the flood's end), never on sleeps.
# KEEL_FLOOD_SECONDS (default 8), KEEL_FLOOD_RATE (default 0: as fast as the flooder goes).
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 11
T=$(dds_tmp)
bound_s=60
flood_s=${KEEL_FLOOD_SECONDS:-8}
flood_rate=${KEEL_FLOOD_RATE:-0}
margin_ms=500  # half crew's heartbeat_timeout_s (1 s, config/crew.toml)

"$KEEL_BIN/keel" keygen "$T/keys.toml" --station 2:net-panel --station 3:other >/dev/null
dds_start "$KEEL_BIN/keel" run --crew-keys "$T/keys.toml" --no-realtime --quiet --duration 600 \
  >"$T/run.json" 2>"$T/run.err"
kp=$DDS_PID

until_sample() {  # until_sample TOPIC PYTHON-EXPR: the first sample s for which EXPR holds
  "$KEEL_BIN/keel-listen" --topic "$1" --timeout "$bound_s" 2>/dev/null |
    /usr/bin/python3 -c '
import json, sys
for line in sys.stdin:
    s = json.loads(line)
    if "holder" in s and eval(sys.argv[1], {"s": s}):
        print(line.strip())
        sys.exit(0)
sys.exit(1)' "$2"
  return "${PIPESTATUS[1]}"
}

"$KEEL_BIN/keel-panel" --key-file "$T/keys.toml" --wait "$bound_s" --station 2 --claim helmsman --role helmsman \
  --set rudder_deg=10 --heartbeat-for 600 >"$T/panel.jsonl" 2>"$T/panel.err" &
panel=$!
DDS_PIDS+=("$panel")
until_sample master_state 's["holder"][0] == 2 and s["controls"][0] == 10.0' >/dev/null
held=$?
check "the real panel (station 2) holds the helm with rudder_deg = 10 before the flood" test $held -eq 0
[[ $held -eq 0 ]] || tail -5 "$T/run.err" "$T/panel.err" | sed 's/^/# /'

# Every master state during the flood (10 Hz), recorded until the flood has ended.
"$KEEL_BIN/keel-listen" --topic master_state --timeout 600 >"$T/during.jsonl" 2>/dev/null &
rec=$!
DDS_PIDS+=("$rec")
"$KEEL_BIN/keel-panel" --key 000102030405060708090a0b0c0d0e0f --wait "$bound_s" --station 2 --role helmsman \
  --set rudder_deg=-30 --flood "$flood_rate" --flood-for "$flood_s" >"$T/flood.json" 2>"$T/flood.err"
frc=$?
read -r written secs < <(/usr/bin/python3 -c 'import json,sys; d=json.loads(open(sys.argv[1]).read()); print(d["flood_written"], d["seconds"])' "$T/flood.json" 2>/dev/null)
rate=$(/usr/bin/python3 -c "print(int(${written:-0} / max(${secs:-1}, 1e-9)))")
check "a forged flood was published: ${written:-0} samples in ${secs:-?} s (${rate}/s, asked ${flood_rate}/s, 0 flat out; rc $frc)" \
  test "$frc" -eq 0 -a "$rate" -ge 5000
after=$(until_sample master_state 'True')
kill "$rec" 2>/dev/null
wait "$rec" 2>/dev/null
check "after the flood station 2 still holds the helm and the rudder order is still 10 (the forged -30 never applied)" \
  /usr/bin/python3 -c 'import json,sys; m=json.loads(sys.argv[1]) or {"holder": [0], "controls": [0]}; sys.exit(not (m["holder"][0] == 2 and m["controls"][0] == 10.0))' "${after:-null}"
check "every master state during the flood: station 2 holds the helm, no autohelm ($(wc -l <"$T/during.jsonl") samples)" \
  /usr/bin/python3 - "$T/during.jsonl" "$flood_s" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if '"holder"' in l]
bad = [(r["tick"], r["holder"][0]) for r in rows if r["holder"][0] != 2 or r["controls"][0] != 10.0]
print("# %d master states, %d not held by station 2 with rudder 10: %s" % (len(rows), len(bad), bad[:5]))
sys.exit(0 if len(rows) >= 5 * float(sys.argv[2]) and not bad else 1)
PY

kill -INT "$kp"  # keel first: the panel is still beating, so a lost helm can only be the flood's doing
wait "$kp"
check "keel run stops on SIGINT and exits 0" test $? -eq 0
kill -INT "$panel"
wait "$panel"
echo "# real panel: $(wc -l <"$T/panel.jsonl") samples sent (rc $?: Keel stopped first)"
if ! /usr/bin/python3 - "$T/run.json" >"$T/verdict.txt" <<'PY'; then
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
d, c, rej = s["dds"], s["crew"], s["rejected"]
pubs = sorted(d["control_by_publisher"], key=lambda p: p["received"])
flood, panel = pubs[-1], pubs[0]
print("lost %d autohelm %s holder %s" % (c["stations_lost"], c["autohelm_engaged"], c["holders"]["helmsman"]))
print("flood received %d delivered %d dropped_share %d dropped_ring %d pending %d" % (
    flood["received"], flood["delivered"], flood["dropped_share"], flood["dropped_ring"], flood["pending"]))
print("panel received %d delivered %d dropped %d pending %d" % (
    panel["received"], panel["delivered"], panel["dropped_share"] + panel["dropped_ring"], panel["pending"]))
print("latency_ms panel %.1f flood %.1f" % (panel["max_latency_ms"], flood["max_latency_ms"]))
print("gap_ms panel %.1f" % panel["max_gap_ms"])
print("bad_mac %d" % rej.get("crew.bad_mac", 0))
print("accounted %d" % int(d["control_received"] == d["control_delivered"] + d["control_dropped"]
                           + sum(p["pending"] for p in pubs)))
print("publishers %d" % len(pubs))
print("allocs %d" % s["allocs_after_freeze"])
PY
  cat "$T/verdict.txt"
  tail -1 "$T/run.json"
fi
sed 's/^/# /' "$T/verdict.txt"
v() { awk -v k="$1" -v n="$2" '$1 == k {print $n}' "$T/verdict.txt"; }
check "the station was never lost and the autohelm never engaged (stations_lost $(v lost 2), autohelm $(v lost 4))" \
  test "$(v lost 2)" = 0 -a "$(v lost 4)" = False -a "$(v lost 6)" = 2
check "the real panel's samples all reached crew ($(v panel 3) received, $(v panel 5) delivered, $(v panel 7) dropped, $(v panel 9) still in the ring at the stop)" \
  test "$(v publishers 2)" = 2 -a "$(v panel 7)" = 0 -a "$(v panel 3)" -eq $(($(v panel 5) + $(v panel 9))) -a "$(v panel 3)" -ge 3
check "forged samples refused: crew.bad_mac $(v bad_mac 2) = the flood's $(v flood 5) delivered" \
  test "$(v bad_mac 2)" -ge 1 -a "$(v bad_mac 2)" = "$(v flood 5)"
check "every forged sample offered to Keel's reader is refused or counted dropped: $(v flood 3) = $(v flood 5) + $(v flood 7) beyond its share + $(v flood 9) ring + $(v flood 11) pending at the stop" \
  test "$(v flood 3)" -eq $(($(v flood 5) + $(v flood 7) + $(v flood 9) + $(v flood 11))) -a "$(v accounted 2)" = 1
check "allocs_after_freeze 0 under the flood" test "$(v allocs 2)" = 0
check "the panel's heartbeats kept a margin: longest silence $(v gap_ms 3) ms, latest $(v latency_ms 3) ms written to taken (each <= ${margin_ms} ms)" \
  /usr/bin/python3 -c 'import sys; sys.exit(not (0 < float(sys.argv[1]) <= float(sys.argv[3]) and 0 < float(sys.argv[2]) <= float(sys.argv[3])))' \
  "$(v gap_ms 3)" "$(v latency_ms 3)" "$margin_ms"
