#!/usr/bin/env bash
# canmatrix (Debian python3-canmatrix) judges Keel's CAN encoding byte for byte, for every
# message of panels_can/keel_consoles.dbc (tests/panels_can/canmatrix_check.py).
set -uo pipefail
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${KEEL_BIN:-$root/build/bin}
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan "$(grep -c '^BO_ ' "$root/panels_can/keel_consoles.dbc")"  # one check per message
/usr/bin/python3 -c 'import canmatrix' 2>/dev/null ||
  bail "canmatrix importable by /usr/bin/python3 (make deps installs python3-canmatrix)"
tap_run /usr/bin/python3 "$root/tests/panels_can/canmatrix_check.py" "$root/panels_can/keel_consoles.dbc" "$bin/keel-cantool"
