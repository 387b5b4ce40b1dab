#!/usr/bin/env bash
# Real-time cost of DDS (issue 16 item 3): `keel run` at 50 Hz with DDS on beside cyclictest
# at the same rate and priority on the same CPU, and a `keel run --no-dds` (its own DIS port)
# beside a second cyclictest on the other CPU, all four at the same time, in
# KEEL_DDS_RT_ROUNDS rounds (default 3) that together last KEEL_DDS_RT_SECONDS (default 60);
# the CPUs swap roles each round. Per round: wake-up lateness p50/p99/max of each, and the
# emit phase's maximum and mean with and without DDS.
# Why pairs on one CPU and rounds: on a virtual machine one vCPU can be much noisier than
# the other for seconds at a time (host load, device interrupts), so a p99 measured on
# whichever CPU each process happened to sleep on compares the CPUs, not the loops.
# Target: keel's p99 lateness with DDS <= 1.5 x cyclictest's on the same CPU at the same
# time (the median of the rounds' ratios; every round's figures in the note).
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
rounds=${KEEL_DDS_RT_ROUNDS:-3}
((rounds >= 1)) || rounds=1
round_secs=$(((secs + rounds - 1) / rounds))
rate=50
interval_us=$((1000000 / rate))
ncpu=$(nproc)

for ((r = 0; r < rounds; r++)); do
  a=$((r % ncpu)) b=$(((r + 1) % ncpu))
  printf '[realtime]\ncpu = %d\n' "$a" >"$tmp/cpu-dds.toml"
  printf '[realtime]\ncpu = %d\n' "$b" >"$tmp/cpu-nodds.toml"
  "$bin/keel" run --config "$tmp/cpu-dds.toml" --rate "$rate" --duration "$round_secs" --quiet --dds \
    >"$tmp/dds.$r.json" 2>"$tmp/dds.$r.err" &
  kd=$!
  "$bin/keel" run --config "$tmp/cpu-nodds.toml" --rate "$rate" --duration "$round_secs" --quiet --no-dds \
    --dis 127.0.0.1:3001 >"$tmp/nodds.$r.json" 2>"$tmp/nodds.$r.err" &
  kn=$!
  cyclictest -t1 -a"$a" -p50 -m -q -i"$interval_us" -D"$round_secs" -h 100000 >"$tmp/cyc.$r.out" 2>"$tmp/cyc.$r.err" &
  ca=$!
  cyclictest -t1 -a"$b" -p50 -m -q -i"$interval_us" -D"$round_secs" -h 100000 >"$tmp/cycb.$r.out" 2>"$tmp/cycb.$r.err" &
  cb=$!
  wait "$kd" "$kn" "$ca" "$cb"
  echo "$a $b" >"$tmp/cpus.$r"
done
/usr/bin/python3 - "$tmp" "$rounds" "$out/dds_rt.json" "$secs" "$round_secs" "$rate" "$root/tools/bench" <<'PY'
import json, statistics, sys
tmp, rounds, out_p, secs, round_secs, rate, bench_dir = sys.argv[1:]
rounds = int(rounds)
sys.path.insert(0, bench_dir)
from results import cyclictest_hist  # one parser of cyclictest's histogram
load = [float(x) for x in open("/proc/loadavg").read().split()[:3]]

def summary(path):
    try:
        lines = open(path).read().strip().splitlines()
        return json.loads(lines[-1]) if lines else {}
    except (OSError, ValueError):
        return {}

def hist(path):
    try:
        return cyclictest_hist(open(path).read())
    except OSError:
        return {}

ratio = lambda a, b: a / b if b else None
fmt = lambda x: "-" if x is None else f"{x:.2f}"
print(f"{'case (' + rate + ' Hz, ' + round_secs + ' s a round, same time)':44s} {'p50 us':>7s} {'p99 us':>7s}"
      f" {'max us':>7s} {'emit max':>9s} {'emit mean':>10s} {'p99 / cyclictest':>17s}")
rows = []
fifo = locked = pinned = True
host = set()  # host services keel run found delaying wake-ups (DAMON sampling physical memory)
# Per case (DDS on, --no-dds): the rounds' p99 ratios to the same CPU's cyclictest, emit max
# and mean (wall), emit CPU mean.
dds = {"r99": [], "emit_max": [], "emit_mean": [], "cpu_emit": []}
nodds = {"r99": [], "emit_max": [], "emit_mean": [], "cpu_emit": []}

def case(r, cpu, label, row_label, s, c, acc):
    """One keel run beside its cyclictest: prints both lines, records the figures in acc, and
    returns the round's row for the note."""
    L, E = s["lateness_us"], s["phase_time"]["emit"]
    r99 = ratio(L["p99"], c["p99"])
    acc["r99"].append(r99)
    acc["emit_max"].append(E["max_us"]); acc["emit_mean"].append(E["mean_us"])
    acc["cpu_emit"].append(s["phase_cpu"]["emit"]["mean_us"])
    print(f"{'round ' + str(r) + ' CPU ' + cpu + ': cyclictest -p50':44s} {c['p50']:7d} {c['p99']:7d} {c['max']:7d}")
    print(f"{'round ' + str(r) + ' CPU ' + cpu + ': ' + label:44s} {L['p50']:7d} {L['p99']:7d} {L['max']:7d}"
          f" {E['max_us']:9.1f} {E['mean_us']:10.2f} {fmt(r99):>17s}")
    return (f"cpu{cpu}: {row_label} {L['p50']}/{L['p99']}/{L['max']} cyclictest {c['p50']}/{c['p99']}/{c['max']}"
            f" ({fmt(r99)})")

for r in range(rounds):
    a, b = open(f"{tmp}/cpus.{r}").read().split()
    d, nd = summary(f"{tmp}/dds.{r}.json"), summary(f"{tmp}/nodds.{r}.json")
    c, cb = hist(f"{tmp}/cyc.{r}.out"), hist(f"{tmp}/cycb.{r}.out")
    if not d.get("lateness_us") or not c:
        print(f"round {r}: incomplete (keel run with DDS or its cyclictest produced no figures)")
        continue
    rt = d.get("realtime", {})
    fifo, locked, pinned = fifo and rt.get("fifo"), locked and rt.get("memory_locked"), pinned and rt.get("pinned")
    host.update(rt.get("host_interference", []))
    row = f"r{r} " + case(r, a, "keel run, DDS on", "keel", d, c, dds)
    if nd.get("lateness_us") and cb:
        row += "; " + case(r, b, "keel run --no-dds", "--no-dds", nd, cb, nodds)
    rows.append(row)
r99s, n99s = dds["r99"], nodds["r99"]
emit_max, emit_mean, cpu_emit = dds["emit_max"], dds["emit_mean"], dds["cpu_emit"]
nemit_max, nemit_mean, ncpu_emit = nodds["emit_max"], nodds["emit_mean"], nodds["cpu_emit"]
if not r99s:
    print("dds_rt_bench: incomplete (no round produced figures)")
    sys.exit(0)
med = statistics.median(r99s)
nmed = statistics.median(n99s) if n99s else None
if host:
    print("host interference (keel run's warning): " + "; ".join(sorted(host)))
print(f"keel DDS on / cyclictest p99 on the same CPU, median of {len(r99s)} rounds: {med:.2f}"
      f" (--no-dds: {fmt(nmed)}); load {load}")
rec = {
    "dds_lateness_ratio_vs_cyclictest": {
        "value": round(med, 3), "unit": "x, p99 wake-up lateness of keel run 50 Hz DDS on / cyclictest's"
                                        " (same CPU, same time; median of rounds)",
        "floor": {"name": f"cyclictest -p50 -i{1000000 // int(rate)} on the same CPU", "value": 1.0},
        "ratio": round(med, 3), "target": "<= 1.5", "loadavg": load,
        "note": f"{len(r99s)} rounds of {round_secs} s, p50/p99/max us: " + "; ".join(rows)
                + f". --no-dds / its cyclictest median {fmt(nmed)}. keel fifo {fifo}, memory_locked {locked},"
                  f" pinned {pinned}; host interference: {'; '.join(sorted(host)) or 'none found'}"
                  " (docs/realtime-host.md)"},
    "dds_emit_max_us": {
        "value": round(max(emit_max), 1), "unit": "us, emit phase max, keel run 50 Hz DDS on",
        "floor": {"name": "emit phase max of keel run --no-dds (same time)",
                  "value": round(max(nemit_max), 1) if nemit_max else None},
        "ratio": round(max(emit_max) / max(nemit_max), 3) if nemit_max and max(nemit_max) else None,
        "target": "", "loadavg": load,
        "note": f"emit mean {statistics.mean(emit_mean):.2f} us with DDS, "
                f"{statistics.mean(nemit_mean) if nemit_mean else 0:.2f} us without; emit CPU mean "
                f"{statistics.mean(cpu_emit):.2f} us with DDS, {statistics.mean(ncpu_emit) if ncpu_emit else 0:.2f}"
                " us without (sampled ticks)"},
}
json.dump(rec, open(out_p, "w"), indent=1)
print(f"wrote {out_p}")
PY
