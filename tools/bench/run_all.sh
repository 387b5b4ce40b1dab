#!/usr/bin/env bash
# make bench: runs keel-bench (Google Benchmark) and every tools/bench/*_bench.sh, and
# prints each case's time with its ratio to the baseline measured in the same run; then
# tools/bench/results.py writes the record, build/bench/results.json (every key figure
# beside its floor or peer from the same run, the load average, the git revision), and
# prints its table (KEEL_BENCH_README=1 also writes that table into README.md).
set -euo pipefail
bin=${1:?usage: run_all.sh BIN_DIR}
shift
root=$(cd "$(dirname "$0")/../.." && pwd)
export KEEL_BIN=$(cd "$bin" && pwd) KEEL_ROOT=$root
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
out=$(mktemp /tmp/keel-bench.XXXXXX.json)
"$bin/keel-bench" --benchmark_format=json --benchmark_out="$out" --benchmark_out_format=json \
  --benchmark_min_time=0.2 "$@" >/dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
runs = [b for b in d["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
def ns(b):
    scale = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
    return b["real_time"] * scale
base = next(ns(b) for b in runs if b["name"].startswith("BM_Baseline"))
print(f"{'case':58s} {'ns':>14s} {'x baseline':>11s}  counters")
for b in runs:
    extra = " ".join(f"{k}={v:.4g}" for k, v in b.items()
                     if k not in ("name","family_index","per_family_instance_index","run_name",
                                  "run_type","repetitions","repetition_index","threads",
                                  "iterations","real_time","cpu_time","time_unit","label")
                     and isinstance(v, (int, float)))
    print(f"{b['name']:58s} {ns(b):14.1f} {ns(b)/base:11.2f}  {extra}")
PY
rm -f "$out"
for s in "$root"/tools/bench/*_bench.sh; do
  [[ -f $s ]] || continue
  echo "== $(basename "$s")"
  bash "$s"
done
echo "== results (tools/bench/results.py)"
readme=()
[[ -n ${KEEL_BENCH_README:-} ]] && readme=(--readme "$root/README.md")
/usr/bin/python3 "$root/tools/bench/results.py" "$bin" "${KEEL_BUILD:-$root/build}/bench/results.json" "${readme[@]}"
