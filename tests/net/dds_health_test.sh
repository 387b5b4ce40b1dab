#!/usr/bin/env bash
# keel run publishes rt/keel/health; keel-listen prints it as JSON lines; a listener that
# joins after the only report still gets it (transient local); allocs_after_freeze stays
# 0 with DDS attached.
source "$(dirname "$0")/dds_lib.sh"
dds_enter_netns "$@"
plan 9
T=$(dds_tmp)

dds_start "$KEEL_BIN/keel" run --dds --no-realtime --quiet --duration 6 >"$T/run.json" 2>"$T/run.err"
keel_pid=$DDS_PID
"$KEEL_BIN/keel-listen" --topic health --count 3 --timeout 20 >"$T/health.jsonl" 2>"$T/listen.err"
rc=$?
check "keel-listen --topic health --count 3 exits 0 (rc=$rc)" test "$rc" -eq 0
check "three JSON lines" test "$(wc -l <"$T/health.jsonl")" -eq 3
if /usr/bin/python3 - "$T/health.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert all(r["rate_hz"] == 50.0 for r in rows), rows
ticks = [r["tick"] for r in rows]
assert all(b - a == 50 for a, b in zip(ticks, ticks[1:])), ticks
for r in rows:
    assert r["t_sample_ns"] == r["tick"] * 20_000_000, r
    assert len(r["phase_max_ns"]) == 5 and len(r["lateness_hist"]) == 16, r
    assert r["refusal_count"] == len(r["refusals"]), r
    assert r["dds_write_errors"] == 0, r
assert rows[-1]["max_tick_cpu_ns"] > 0, rows[-1]  # (the tick-0 report precedes its own figures)
for f in ("max_tick_ns", "max_tick_cpu_ns", "max_inputs_per_tick"):
    assert all(a[f] <= b[f] for a, b in zip(rows, rows[1:])), (f, [r[f] for r in rows])
PY
then ok "health samples: 1 Hz at 50 Hz ticks, t_sample = tick x 20 ms, arrays sized, worst-tick figures carried"; else not_ok "health sample contents"; fi
wait "$keel_pid"
krc=$?
check "keel run --dds exits 0 (rc=$krc)" test "$krc" -eq 0
grep -q 'keel: dds on domain 0' "$T/run.err" && ok "keel says where its DDS configuration came from" ||
  { not_ok "start-up line names the DDS configuration"; cat "$T/run.err"; }
if /usr/bin/python3 - "$T/run.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
assert s["allocs_after_freeze"] == 0 and s["frees_after_freeze"] == 0, s
d = s["dds"]
assert d["topics"]["health"]["handed_off"] >= 5, d
assert d["topics"]["health"]["written"] + d["topics"]["health"]["ring_dropped"] == d["topics"]["health"]["handed_off"], d
assert d["write_errors"] == 0, d
PY
then ok "summary: allocs_after_freeze 0 with DDS attached; every health sample written or counted"; else not_ok "summary with DDS"; cat "$T/run.json"; fi

# Late joiner: health_hz = 0.1 publishes tick 0 and then nothing for 10 s; a listener
# started after another listener got it must still get that one sample (transient local, keep last 1).
printf '[dds]\ndomain_id = 1\nhealth_hz = 0.1\n' >"$T/late.toml"
dds_start "$KEEL_BIN/keel" run --config "$T/late.toml" --no-realtime --quiet --duration 9 >/dev/null 2>&1
# Late by construction, not by a sleep (issue 15 item 22): a first listener sees the tick-0
# report; the second starts after it, when nothing more is published for 10 s.
"$KEEL_BIN/keel-listen" --domain 1 --topic health --count 1 --timeout 10 >"$T/first.jsonl" 2>/dev/null
check "a first listener got the tick-0 health report (rc=$?)" test -s "$T/first.jsonl"
"$KEEL_BIN/keel-listen" --domain 1 --topic health --count 1 --timeout 5 >"$T/late.jsonl" 2>/dev/null
check "a late keel-listen gets the one health report already published" \
  /usr/bin/python3 -c 'import json,sys; r=json.loads(open(sys.argv[1]).read()); sys.exit(r["tick"] != 0)' "$T/late.jsonl"

# --no-dds: no participant at all (nothing to hear within 3 s).
dds_start "$KEEL_BIN/keel" run --no-dds --no-realtime --quiet --duration 5 >"$T/nodds.json" 2>&1
"$KEEL_BIN/keel-listen" --topic health --count 1 --timeout 3 >/dev/null 2>&1
check "keel run --no-dds publishes nothing" test $? -eq 1
