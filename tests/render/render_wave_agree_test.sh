#!/usr/bin/env bash
# The kernel process (keel sea: the wave model of the run configuration, as keel run uses
# it) and the renderer process (keel-render --probe) give the same surface height at the
# same points to the last bit (hex floats compared as text), for several sea states.
set -uo pipefail
source "$(dirname "$0")/../lib/tap.sh"
plan 5  # four sea states and the pinned constant
: "${KEEL_BIN:?run through make test}"
pts=(--at 100,200,30 --at -5000.5,12345.25,86399.9 --at 0,0,0)
for ss in 2 4 6 9; do
  k=$("$KEEL_BIN/keel" sea --sea-state $ss --sea-seed 12345 --wind-from 45 "${pts[@]}" |
      /usr/bin/python3 -c 'import json,sys; print(" ".join(h["hex"] for h in json.load(sys.stdin)["heights"]))')
  r=$("$KEEL_BIN/keel-render" --probe 100,200,30 --probe -5000.5,12345.25,86399.9 --probe 0,0,0 \
        --sea-state $ss --sea-seed 12345 --wind-from 45 |
      /usr/bin/python3 -c 'import json,sys; print(" ".join(h["hex"] for h in json.load(sys.stdin)["heights"]))')
  if [[ -n $k && $k == "$r" ]]; then ok "sea state $ss: keel and keel-render agree to the bit ($k)"
  else nok "sea state $ss: keel '$k' vs keel-render '$r'"; fi
done
# The same constant the unit test pins (tests/dynamics/waves_test.cpp): state 4, seed 12345.
k=$("$KEEL_BIN/keel" sea --sea-state 4 --sea-seed 12345 --wind-from 45 --at 100,200,30)
check "height at (100, 200) m, 30 s is -0x1.8d91c1f88812bp-1" grep -q '"hex":"-0x1.8d91c1f88812bp-1"' <<<"$k"
exit $((fails > 0))
