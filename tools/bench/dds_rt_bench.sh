#!/usr/bin/env bash
# Real-time cost of DDS (issue 16 item 3): `keel run` at 50 Hz with DDS on, for
# KEEL_DDS_RT_SECONDS (default 60), beside cyclictest at the same rate and priority and a
# `keel run --no-dds` (its own DIS port), all three at the same time: wake-up lateness
# p50/p99/max of each, and the emit phase's maximum and mean with and without DDS.
# Target: keel's lateness with DDS <= 1.5 x cyclictest's (p99; p50 and max beside it).
# In a private network namespace when the host allows it (no other session's DIS or DDS
# traffic reaches these processes; loopback only either way).
# Writes $KEEL_BUILD/bench/dds_rt.json (the format of build/bench/results.json) and prints
# a table; tools/bench/results.py folds it into the record.
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${KEEL_BIN:-$root/build/bin}
out=${KEEL_BUILD:-$root/build}/bench
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
source "$root/tools/netns.sh"
in_private_netns "$0" "$@"
mkdir -p "$out"
rm -f "$out/dds_rt.json"  # no stale figures: results.py notes a missing file
tmp=$(mktemp -d /tmp/keel-dds-rt-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
secs=${KEEL_DDS_RT_SECONDS:-60}
rate=50
interval_us=$((1000000 / rate))

"$bin/keel" run --rate "$rate" --duration "$secs" --quiet --dds >"$tmp/dds.json" 2>"$tmp/dds.err" &
kd=$!
"$bin/keel" run --rate "$rate" --duration "$secs" --quiet --no-dds --dis 127.0.0.1:3001 \
  >"$tmp/nodds.json" 2>"$tmp/nodds.err" &
kn=$!
cyclictest -t1 -p50 -m -q -i"$interval_us" -D"$secs" -h 100000 >"$tmp/cyc.out" 2>"$tmp/cyc.err" &
cy=$!
wait "$kd" "$kn" "$cy"
/usr/bin/python3 - "$tmp/dds.json" "$tmp/nodds.json" "$tmp/cyc.out" "$out/dds_rt.json" "$secs" "$rate" "$root/tools/bench" <<'PY'
import json, os, sys
dds_p, nodds_p, cyc_p, out_p, secs, rate, bench_dir = sys.argv[1:]
sys.path.insert(0, bench_dir)
from results import cyclictest_hist  # one parser of cyclictest's histogram
load = [float(x) for x in open("/proc/loadavg").read().split()[:3]]

def summary(path):
    lines = open(path).read().strip().splitlines()
    return json.loads(lines[-1]) if lines else {}

d, nd, c = summary(dds_p), summary(nodds_p), cyclictest_hist(open(cyc_p).read())
if not d.get("lateness_us") or not c:
    print("dds_rt_bench: incomplete (keel run with DDS or cyclictest produced no figures)")
    sys.exit(0)
L, E = d["lateness_us"], d["phase_time"]["emit"]
NL = nd.get("lateness_us", {})
NE = nd.get("phase_time", {}).get("emit", {})
print(f"{'case (' + secs + ' s at ' + rate + ' Hz, same time)':40s} {'p50 us':>8s} {'p99 us':>8s} {'max us':>8s}"
      f" {'emit max us':>12s} {'emit mean us':>13s}")
print(f"{'cyclictest -p50 (peer)':40s} {c['p50']:8d} {c['p99']:8d} {c['max']:8d}")
print(f"{'keel run, DDS on':40s} {L['p50']:8d} {L['p99']:8d} {L['max']:8d} {E['max_us']:12.1f} {E['mean_us']:13.2f}")
if NL:
    print(f"{'keel run --no-dds':40s} {NL['p50']:8d} {NL['p99']:8d} {NL['max']:8d} {NE['max_us']:12.1f}"
          f" {NE['mean_us']:13.2f}")
ratio = lambda a, b: a / b if b else None
r50, r99, rmax = ratio(L["p50"], c["p50"]), ratio(L["p99"], c["p99"]), ratio(L["max"], c["max"])
fmt = lambda x: "-" if x is None else f"{x:.2f}"
print(f"keel DDS on / cyclictest lateness: p50 {fmt(r50)}, p99 {fmt(r99)}, max {fmt(rmax)}; load {load}")
rt = d.get("realtime", {})
note_rt = f"keel fifo {rt.get('fifo')}, memory_locked {rt.get('memory_locked')}"
rec = {
    "dds_lateness_ratio_vs_cyclictest": {
        "value": L["p99"], "unit": "us p99 wake-up lateness, keel run 50 Hz DDS on",
        "floor": {"name": f"cyclictest -p50 -i{1000000 // int(rate)} p99 (same time)", "value": c["p99"]},
        "ratio": round(r99, 3) if r99 is not None else None, "target": "<= 1.5", "loadavg": load,
        "note": f"{secs} s; keel p50 {L['p50']} p99 {L['p99']} p999 {L.get('p999')} max {L['max']} us; "
                f"cyclictest p50 {c['p50']} p99 {c['p99']} max {c['max']} us (ratios p50 {fmt(r50)}, max {fmt(rmax)}); "
                f"--no-dds at the same time p50 {NL.get('p50')} p99 {NL.get('p99')} max {NL.get('max')} us; {note_rt}"},
    "dds_emit_max_us": {
        "value": round(E["max_us"], 1), "unit": "us, emit phase max, keel run 50 Hz DDS on",
        "floor": {"name": "emit phase max of keel run --no-dds (same time)",
                  "value": round(NE["max_us"], 1) if NE else None},
        "ratio": round(E["max_us"] / NE["max_us"], 3) if NE.get("max_us") else None, "target": "", "loadavg": load,
        "note": f"emit mean {E['mean_us']:.2f} us with DDS, {NE.get('mean_us', 0):.2f} us without; "
                f"emit CPU mean {d['phase_cpu']['emit']['mean_us']:.2f} us with DDS, "
                f"{nd.get('phase_cpu', {}).get('emit', {}).get('mean_us', 0):.2f} us without (sampled ticks)"},
}
json.dump(rec, open(out_p, "w"), indent=1)
print(f"wrote {out_p}")
PY
