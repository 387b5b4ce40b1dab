# Sourced by the DDS tests (tests/net/dds_lib.sh) and benchmarks (tools/bench/dds_*.sh): re-run
# the calling script in a private network namespace when the host allows it (loopback only
# either way; on the host's loopback, domain 0 carries every other DDS process's traffic
# too). Call as: in_private_netns "$0" "$@" (returns only when it could not).
in_private_netns() {
  [[ -n ${KEEL_DDS_NETNS:-} ]] && return 0
  local u
  for u in "unshare -n" "unshare -rn"; do
    if $u sh -c 'ip link set lo up' 2>/dev/null; then
      export KEEL_DDS_NETNS=1
      exec $u bash -c 'ip link set lo up && exec bash "$0" "$@"' "$@"
    fi
  done
}
