#!/usr/bin/env bash
# No DDS packet leaves the loopback interface. Deliberately NOT in a private namespace:
# keel and keel-listen exchange DDS in the host's namespace while tshark captures RTPS
# (UDP payload starting "RTPS") on every real interface that is up, and on lo. Every real
# interface must see zero RTPS packets; lo must see some (so the capture itself works).
# Run twice: with CYCLONEDDS_URI=config/cyclonedds-loopback.xml (what make test exports)
# and with CYCLONEDDS_URI unset (Keel's embedded copy of that file).
# Also: Cyclone accepts the shipped XML without a warning or error.
source "$(dirname "$0")/dds_lib.sh"
T=$(dds_tmp)
mapfile -t ifaces < <(ip -o link show up | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -vx lo)
plan $((2 + 2 * (2 + ${#ifaces[@]})))
domain=$((150 + $$ % 80))  # away from other runs on this host's loopback
rtps='udp and udp[8:4] = 0x52545053'
# On lo, only this domain's ports (RTPS port mapping: 7400 + 250 x domain + 0..249).
base=$((7400 + 250 * domain))
rtps_here="$rtps and udp portrange $base-$((base + 249))"

# Cyclone's own verdict on the shipped configuration (it refuses to create a participant
# on an unknown element or a bad value, and traces what it took from the file).
CYCLONEDDS_URI="$CYCLONEDDS_URI,<Tracing><Verbosity>config</Verbosity><OutputFile>$T/cdds.log</OutputFile></Tracing>" \
  "$KEEL_BIN/keel-listen" --domain "$domain" --topic health --timeout 0.5 >/dev/null 2>"$T/cfg.err"
cfg_rc=$?
if ((cfg_rc == 0)) &&
   grep -q 'config: Domain/General/Interfaces/NetworkInterface\[@name\]: lo' "$T/cdds.log" &&
   grep -q 'config: Domain/General/AllowMulticast/#text: false' "$T/cdds.log" &&
   grep -q 'config: Domain/Discovery/Peers/Peer\[@Address\]: 127.0.0.1' "$T/cdds.log" &&
   ! grep -vE 'config: Domain/Tracing|extmask:' "$T/cdds.log" | grep -qiE 'unknown element|invalid|deprecated|warning'; then
  ok "Cyclone 0.10 takes config/cyclonedds-loopback.xml: interface lo, multicast off, peer 127.0.0.1, no complaint"
else
  not_ok "Cyclone's view of config/cyclonedds-loopback.xml (rc=$cfg_rc)"
  cat "$T/cfg.err"; grep -iE 'warn|error|unknown|invalid|Interface|Multicast|Peer' "$T/cdds.log" | head
fi
if grep -q 'selected interfaces: lo' "$T/cdds.log" || grep -q 'interfaces: lo ' "$T/cdds.log" ; then
  ok "Cyclone selected lo only"
else
  not_ok "Cyclone interface selection"; grep -i interface "$T/cdds.log" | head
fi

if ((${#ifaces[@]} == 0)); then
  skip_rest "no real interface is up: nothing could leave loopback"
fi
if ! tshark -D >/dev/null 2>&1; then
  skip_rest "tshark cannot list capture interfaces here (needs capture permission)"
fi

capture() {  # capture NAME IFACE FILTER: start tshark, wait until it is capturing
  local name=$1 ifc=$2 filter=$3
  tshark -i "$ifc" -f "$filter" -w "$T/$name.pcapng" -q >"$T/$name.tshark.log" 2>&1 &
  DDS_PIDS+=($!)
  eval "pid_$name=$!"
  for _ in $(seq 1 100); do
    grep -q "Capturing on" "$T/$name.tshark.log" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
packets() { tshark -r "$T/$1.pcapng" 2>/dev/null | wc -l; }

exchange() {  # one keel run + listener; unset_uri=1 runs without CYCLONEDDS_URI
  local unset_uri=$1 envs=()
  [[ $unset_uri == 1 ]] && envs=(-u CYCLONEDDS_URI)
  printf '[dds]\ndomain_id = %d\n' "$domain" >"$T/dom.toml"
  env "${envs[@]}" "$KEEL_BIN/keel" run --config "$T/dom.toml" --dds --no-realtime --quiet --duration 4 >/dev/null 2>&1 &
  local kp=$!
  env "${envs[@]}" "$KEEL_BIN/keel-listen" --domain "$domain" --topic health --count 2 --timeout 15 >"$T/ex$unset_uri.jsonl" 2>/dev/null
  local rc=$?
  wait "$kp"
  return $rc
}

for mode in 0 1; do
  label=$([[ $mode == 1 ]] && echo "CYCLONEDDS_URI unset (embedded loopback config)" || echo "CYCLONEDDS_URI=config/cyclonedds-loopback.xml")
  started=1
  capture "lo$mode" lo "$rtps_here" || started=0
  i=0
  for ifc in "${ifaces[@]}"; do capture "real${mode}_$i" "$ifc" "$rtps" || started=0; i=$((i + 1)); done
  if ((started == 0)); then
    # No capture permission (an unprivileged CI user): the namespace-isolated DDS tests
    # still hold; this proof needs root or CAP_NET_RAW for dumpcap.
    why="tshark could not capture here ($label): $(head -c 200 "$T"/*.tshark.log | tr '\n' ' ')"
    for _ in $(seq $((2 + ${#ifaces[@]}))); do skip "$why"; done
    for p in "${DDS_PIDS[@]}"; do kill "$p" 2>/dev/null; done
    DDS_PIDS=()
    continue
  fi
  exchange "$mode"
  check "DDS exchange on loopback works ($label)" test $? -eq 0
  sleep 1  # let the last packets be written
  for p in "${DDS_PIDS[@]}"; do kill -INT "$p" 2>/dev/null; done
  for p in "${DDS_PIDS[@]}"; do wait "$p" 2>/dev/null; done
  DDS_PIDS=()
  nlo=$(packets "lo$mode")
  check "RTPS packets of domain $domain seen on lo: $nlo ($label)" test "$nlo" -gt 0
  i=0
  for ifc in "${ifaces[@]}"; do
    n=$(packets "real${mode}_$i")
    check "no RTPS packet on $ifc: $n ($label)" test "$n" -eq 0
    i=$((i + 1))
  done
done
