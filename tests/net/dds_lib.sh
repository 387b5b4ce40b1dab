# Sourced by tests/net/dds_*_test.sh. Runs the calling script inside a private network
# namespace (unshare -n, loopback brought up) where the host allows it, so its DDS
# traffic cannot reach any other interface or any other test run; falls back to the
# host's loopback (with the loopback-only Cyclone configuration) otherwise.
#   dds_enter_netns "$@"   first thing in a script (then `plan N`: tests/lib/tap.sh)
#   dds_tmp                a per-script temporary directory (removed at exit)
#   dds_start CMD...       start a background process (killed at exit); pid in DDS_PID
set -uo pipefail
: "${KEEL_BIN:?run through make test (KEEL_BIN)}"
: "${KEEL_ROOT:=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$KEEL_ROOT/config/cyclonedds-loopback.xml}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
. "$KEEL_ROOT/tools/netns.sh"

dds_enter_netns() {
  if [[ -z ${KEEL_DDS_NETNS:-} ]]; then
    in_private_netns "$0" "$@"  # as root unshare -n, else a user namespace (-rn); returns if neither
    export KEEL_DDS_NETNS=0
    echo "# unshare -n not permitted here: plain loopback"
  fi
  if [[ $KEEL_DDS_NETNS == 1 ]]; then echo "# in a private network namespace"; fi
}

DDS_PIDS=()
DDS_TMP=$(mktemp -d /tmp/keel-dds-test.XXXXXX)
dds_cleanup() {
  local p
  for p in "${DDS_PIDS[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${DDS_PIDS[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$DDS_TMP"
}
at_exit dds_cleanup
dds_tmp() { echo "$DDS_TMP"; }
dds_start() {
  "$@" &
  DDS_PID=$!
  DDS_PIDS+=("$DDS_PID")
}
