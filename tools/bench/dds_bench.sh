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
if [[ -z ${KEEL_DDS_NETNS:-} ]]; then
  for u in "unshare -n" "unshare -rn"; do
    if $u sh -c 'ip link set lo up' 2>/dev/null; then
      export KEEL_DDS_NETNS=1
      exec $u bash -c 'ip link set lo up && exec bash "$0" "$@"' "$0" "$@"
    fi
  done
fi
tmp=$(mktemp -d /tmp/keel-dds-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
domain=$((150 + $$ % 80))
size=352  # ~ the serialized VehicleState (fixed-size doubles)
secs=${KEEL_DDS_BENCH_SECONDS:-6}
n_raw=$((200 * (secs - 1)))

# ddsperf: ping/pong at 200 Hz with a VehicleState-sized payload, waitset and listener.
rtt() {  # mode domain -> median over ddsperf's per-second 50% figures (us; one-way: rtt / 2)
  ddsperf -i "$2" -D $((secs + 2)) pong "$1" >/dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  ddsperf -i "$2" -D "$secs" ping 200Hz size "$size" "$1" >"$tmp/ping-$1.out" 2>&1
  wait "$pong"
  sed -nE 's/.* 50% ([0-9.]+)us .*/\1/p' "$tmp/ping-$1.out" | sort -n | awk '{a[NR]=$1} END {if (NR) print a[int((NR+1)/2)]}'
}
ddsperf_ow_us=$(rtt waitset "$domain")
ddsperf_listener_ow_us=$(rtt listener "$((domain + 2))")

# Cyclone-only floor of Keel's stream: the same subscriber, a plain dds_write loop.
"$bin/keel-dds-latency" sub --domain "$((domain + 3))" --count "$n_raw" --timeout $((secs + 10)) >"$tmp/raw.json" &
rawp=$!
sleep 0.5
"$bin/keel-dds-latency" pub --raw --domain "$((domain + 3))" --rate 200 --duration "$secs" >/dev/null
wait "$rawp"

# Keel: kernel emit -> LatestRing -> dds-pub -> dds_write ... dds_take in another process.
n=$((200 * (secs - 1)))
"$bin/keel-dds-latency" sub --domain "$((domain + 1))" --count "$n" --timeout $((secs + 10)) >"$tmp/sub.json" &
subp=$!
sleep 0.5
"$bin/keel-dds-latency" pub --domain "$((domain + 1))" --rate 200 --duration "$secs" >"$tmp/pub.json"
wait "$subp"
/usr/bin/python3 - "$tmp/sub.json" "$tmp/pub.json" "${ddsperf_ow_us:-0}" "${ddsperf_listener_ow_us:-0}" "$tmp/raw.json" <<'PY'
import json, sys
def load(path):
    try:
        return json.loads(open(path).read() or "{}")
    except (OSError, ValueError):
        return {}
sub, pub, raw = load(sys.argv[1]), load(sys.argv[2]), load(sys.argv[5])
ow, ow_l = float(sys.argv[3]), float(sys.argv[4])
print(f"{'case':46s} {'p50 us':>10s} {'p90 us':>10s} {'p99 us':>10s}  notes")
if ow > 0:
    print(f"{'ddsperf ping/pong one-way, waitset (baseline)':46s} {ow:10.1f} {'':>10s} {'':>10s}  ddsperf's 50% figure: round trip / 2")
if ow_l > 0:
    print(f"{'ddsperf ping/pong one-way, listener':46s} {ow_l:10.1f} {'':>10s} {'':>10s}  one hop fewer")
if raw.get("count"):
    print(f"{'cyclone-only VehicleState one-way (raw write)':46s} {raw['p50_us']:10.1f} {raw['p90_us']:10.1f} {raw['p99_us']:10.1f}  "
          f"keel-dds-latency pub --raw: Keel's writer and QoS, no kernel")
if sub.get("count"):
    print(f"{'keel VehicleState one-way (emit -> take)':46s} {sub['p50_us']:10.1f} {sub['p90_us']:10.1f} {sub['p99_us']:10.1f}  "
          f"{sub['count']} samples, allocs_after_freeze {pub.get('allocs_after_freeze')}")
    if "write_to_take_p50_us" in sub:
        print(f"{'  of it dds_write -> take (source timestamp)':46s} {sub['write_to_take_p50_us']:10.1f} "
              f"{sub['write_to_take_p90_us']:10.1f} {'':>10s}  the rest: emit -> dds-pub's dds_write")
if raw.get("count") and sub.get("count"):
    print(f"ratio keel one-way p50 / cyclone-only one-way p50: {sub['p50_us'] / raw['p50_us']:.2f}")
if ow > 0 and sub.get("count"):
    print(f"ratio keel one-way p50 / ddsperf one-way p50: {sub['p50_us'] / ow:.2f}")
else:
    print("dds_bench: incomplete (ddsperf or keel-dds-latency produced no figures)")
PY
