#!/usr/bin/env bash
# VehicleState publish-to-receive latency between two processes (keel-dds-latency: a Keel
# kernel at 200 Hz with the DDS bridge -> a subscriber process), beside Cyclone's own
# ddsperf ping/pong measured in the same run with the same payload size and rate, and beside
# the Cyclone-only floor of Keel's own stream (keel-dds-latency pub --raw: one thread
# calling dds_write with Keel's writer, type and QoS, no kernel and no hand-off).
# ddsperf's per-second "50%" figure is already the one-way estimate: it records
# (now - ping's source timestamp) / 2 (ddsperf.c, process_pong -> update_roundtrip), so it
# is used as printed, not halved again (the script did until 2026-12-22: the baseline was
# half what ddsperf measures). Reported: medians, and the ratio of Keel's one-way median to
# ddsperf's one-way in waitset mode: the thread hops of Keel's path after dds_write (the
# writer's sendmsg, Cyclone's receive thread, a waitset thread that takes). Keel's path has
# one hop more before it (the kernel thread's hand-off to dds-pub); ddsperf's default,
# listener mode (the receive thread answers itself, one hop fewer) is shown beside it.
# In a private network namespace when the host allows it (loopback only either way).
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${KEEL_BIN:-$root/build/bin}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
source "$root/tools/netns.sh"
in_private_netns "$0" "$@"
tmp=$(mktemp -d /tmp/keel-dds-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
domain=$((100 + $$ % 80))
size=352  # ~ the serialized VehicleState (fixed-size doubles)
secs=${KEEL_DDS_BENCH_SECONDS:-6}
# Rounds of (ddsperf waitset, Cyclone-only stream, Keel) back to back: each ratio is taken
# within one round (the same minute's load), the figures are medians over the rounds.
rounds=${KEEL_DDS_BENCH_ROUNDS:-3}
n=$((200 * (secs - 1)))

# ddsperf: ping/pong at 200 Hz with a VehicleState-sized payload, waitset and listener.
rtt() {  # mode domain tag -> median over ddsperf's per-second 50% figures (us; one-way: rtt / 2)
  ddsperf -i "$2" -D $((secs + 2)) pong "$1" >/dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  ddsperf -i "$2" -D "$secs" ping 200Hz size "$size" "$1" >"$tmp/ping-$3.out" 2>&1
  wait "$pong"
  sed -nE 's/.* 50% ([0-9.]+)us .*/\1/p' "$tmp/ping-$3.out" | sort -n | awk '{a[NR]=$1} END {if (NR) print a[int((NR+1)/2)]}'
}
stream() {  # domain out.json [--raw] -> keel-dds-latency sub's JSON (pub's into out.json.pub)
  "$bin/keel-dds-latency" sub --domain "$1" --count "$n" --timeout $((secs + 10)) >"$2" &
  local subp=$!
  sleep 0.5
  "$bin/keel-dds-latency" pub ${3:-} --domain "$1" --rate 200 --duration "$secs" >"$2.pub"
  wait "$subp"
}
ddsperf_listener_ow_us=$(rtt listener "$domain" listener)
for ((r = 0; r < rounds; r++)); do
  d=$((domain + 1 + 3 * r))
  rtt waitset "$d" "waitset-$r" >"$tmp/ow.$r"
  # Cyclone-only floor of Keel's stream: the same subscriber, a plain dds_write loop.
  stream $((d + 1)) "$tmp/raw.$r.json" --raw
  # Keel: kernel emit -> LatestRing -> dds-pub -> dds_write ... dds_take in another process.
  stream $((d + 2)) "$tmp/sub.$r.json"
done
/usr/bin/python3 - "$tmp" "$rounds" "${ddsperf_listener_ow_us:-0}" <<'PY'
import json, os, statistics, sys
tmp, rounds, ow_l = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
def load(path):
    try:
        return json.loads(open(path).read() or "{}")
    except (OSError, ValueError):
        return {}
def num(path):
    try:
        return float(open(path).read().strip() or 0)
    except (OSError, ValueError):
        return 0.0
R = [(num(os.path.join(tmp, f"ow.{r}")), load(os.path.join(tmp, f"raw.{r}.json")),
      load(os.path.join(tmp, f"sub.{r}.json")), load(os.path.join(tmp, f"sub.{r}.json.pub"))) for r in range(rounds)]
R = [x for x in R if x[0] > 0 and x[1].get("count") and x[2].get("count")]
med = lambda v: statistics.median(v) if v else 0.0
print(f"{'case (median of per-round figures)':46s} {'p50 us':>10s} {'p90 us':>10s} {'p99 us':>10s}  notes")
if ow_l > 0:
    print(f"{'ddsperf ping/pong one-way, listener':46s} {ow_l:10.1f} {'':>10s} {'':>10s}  one hop fewer (one window)")
if not R:
    print("dds_bench: incomplete (ddsperf or keel-dds-latency produced no figures)")
    sys.exit(0)
ow = med([x[0] for x in R])
print(f"{'ddsperf ping/pong one-way, waitset (baseline)':46s} {ow:10.1f} {'':>10s} {'':>10s}  ddsperf's 50% figure: round trip / 2")
for name, i, note in (("cyclone-only VehicleState one-way (raw write)", 1, "keel-dds-latency pub --raw: Keel's writer and QoS, no kernel"),
                      ("keel VehicleState one-way (emit -> take)", 2, f"{R[0][2]['count']} samples a round, allocs_after_freeze {[x[3].get('allocs_after_freeze') for x in R]}")):
    print(f"{name:46s} {med([x[i]['p50_us'] for x in R]):10.1f} {med([x[i]['p90_us'] for x in R]):10.1f} "
          f"{med([x[i]['p99_us'] for x in R]):10.1f}  {note}")
print(f"{'  of it dds_write -> take (source timestamp)':46s} {med([x[2]['write_to_take_p50_us'] for x in R]):10.1f} "
      f"{med([x[2]['write_to_take_p90_us'] for x in R]):10.1f} {'':>10s}  the rest: emit -> dds-pub's dds_write")
rr = [x[2]['p50_us'] / x[1]['p50_us'] for x in R]
rd = [x[2]['p50_us'] / x[0] for x in R]
print("rounds: " + "; ".join(f"ddsperf {x[0]:.1f} raw {x[1]['p50_us']:.1f} keel {x[2]['p50_us']:.1f}" for x in R))
print(f"ratio keel one-way p50 / cyclone-only one-way p50: {med(rr):.2f} (rounds {' '.join(f'{v:.2f}' for v in rr)})")
print(f"ratio keel one-way p50 / ddsperf one-way p50: {med(rd):.2f} (rounds {' '.join(f'{v:.2f}' for v in rd)})")
PY
