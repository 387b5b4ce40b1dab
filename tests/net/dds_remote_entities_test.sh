#!/usr/bin/env bash
# rt/keel/remote_entities: Keel B's DIS remote entity table, on DDS. Keel A (a scripted
# own ship on a known straight track, DDS off) sends Entity State PDUs to keel B over
# loopback UDP; keel-listen on B's domain gets A's entity keyed by its DIS id, with A's
# identity and a dead-reckoned position on A's track. When A stops, B's table drops the
# entity after its timeout and the DDS instance is disposed.
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 4
T=$(dds_tmp)

common='[kernel]
rate_hz = 50
[realtime]
lock_memory = false
fifo_priority = 0
[world]
origin_lat_deg = 36.9
origin_lon_deg = -75.0'
cat >"$T/a.toml" <<EOF
$common
[dis]
exercise = 3
site = 7
application = 11
entity = 42
marking = "KEEL-A"
entity_type = [1, 4, 225, 3, 5, 1, 0]
heartbeat_s = 1.0
address = "127.0.0.1:3102"
listen = "127.0.0.1:3101"
[scripted_ownship]
enabled = true
north_m = 150
east_m = -80
depth_m = 60
heading_deg = 30
[[scripted_ownship.leg]]
duration_s = 1000
speed_mps = 5
EOF
cat >"$T/b.toml" <<EOF
$common
[dis]
exercise = 3
site = 7
application = 11
entity = 99
marking = "KEEL-B"
heartbeat_s = 1.0
address = "127.0.0.1:3101"
listen = "127.0.0.1:3102"
EOF

dds_start "$KEEL_BIN/keel" run --config "$T/b.toml" --dds --quiet --duration 14 >"$T/b.json" 2>"$T/b.err"
kb=$DDS_PID
dds_start "$KEEL_BIN/keel" run --config "$T/a.toml" --no-dds --quiet --duration 5 >"$T/a.json" 2>"$T/a.err"
ka=$DDS_PID
"$KEEL_BIN/keel-listen" --topic remote_entities --count 10 --timeout 10 >"$T/re.jsonl" 2>"$T/listen.err"
check "keel-listen --topic remote_entities --count 10 (rc=$?)" test $? -eq 0
if /usr/bin/python3 - "$T/re.jsonl" <<'PY'
import json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
bad = [] if rows else ["no samples"]
for r in rows:
    if (r["site"], r["application"], r["entity"]) != (7, 11, 42): bad.append(("id", r["site"], r["application"], r["entity"]))
    if r["marking"] != "KEEL-A" or r["marking_charset"] != 1: bad.append(("marking", r["marking"]))
    if [r[k] for k in ("entity_kind", "entity_domain", "entity_country", "entity_category", "entity_subcategory", "entity_specific")] != [1, 4, 225, 3, 5, 1]:
        bad.append("type")
    n, e, d = r["pos_ned_m"]
    # On A's track: the line through (150, -80) heading 030, at 60 m.
    h = math.radians(30)
    cross = -(n - 150) * math.sin(h) + (e + 80) * math.cos(h)
    if abs(cross) > 1.0 or abs(d - 60) > 1.0: bad.append(("off track", round(cross, 2), round(d, 2)))
    hd = math.degrees(r["heading_rad"]) % 360
    if abs(hd - 30) > 1.0 or abs(math.degrees(r["pitch_rad"])) > 1 or abs(math.degrees(r["roll_rad"])) > 1:
        bad.append(("attitude", hd, r["pitch_rad"], r["roll_rad"]))
    if abs(r["lat_deg"] - 36.9) > 0.01 or abs(r["lon_deg"] + 75.0) > 0.01 or abs(r["alt_m"] + 60) > 1.0:
        bad.append(("geodetic", r["lat_deg"], r["lon_deg"], r["alt_m"]))
    if r["t_update_ns"] > r["t_sample_ns"] or r["updates"] < 1: bad.append(("times", r["t_update_ns"], r["t_sample_ns"]))
if bad:
    print("#", bad[:5])
    sys.exit(1)
PY
then ok "A's entity 7:11:42 KEEL-A type 1:4:225:3:5:1 on A's track (< 1 m cross-track, 60 m, heading 030, lat/lon/alt)"
else not_ok "remote entity sample contents"; head -2 "$T/re.jsonl"; cat "$T/listen.err"; fi
wait "$ka"
wait "$kb"
check "keel B exits 0" test $? -eq 0
if /usr/bin/python3 - "$T/b.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
d = s["dds"]
assert d["topics"]["remote_entities"]["written"] > 0, d
assert d["remote_disposed"] == 1, d            # A went silent: dropped by the table, disposed
assert s["allocs_after_freeze"] == 0, s
PY
then ok "A stopped: B's table dropped it and the DDS instance was disposed (remote_disposed 1); allocs_after_freeze 0"
else not_ok "disposal after A stopped"; tail -1 "$T/b.json"; cat "$T/b.err" | tail -3; fi
