#!/usr/bin/env bash
# keel-render's bottom heightmap (issue 12 Deliver 4: "flat or a heightmap"): a grey PNG
# centred on the origin, north up, white raising the bottom --bottom-relief above
# --bottom-depth. The boat at 50 m over a 90 m bottom; a hill 30 m high under it.
#  - the bottom depth under the own ship is the map's bilinear value (an even-sized map: the
#    origin falls between four pixels), 90 m without the map
#  - the hill brings the sand nearer: the bottom quarter of the undersea chase view is less blue
#    (less water between the eye and the bottom) than over the flat bottom
#  - a file that is not a PNG is refused, naming it
set -uo pipefail
source "$(dirname "$0")/../lib/tap.sh"
plan 6  # the track, 2 pictures, the refusal, 2 checks
: "${KEEL_BIN:?run through make test}"
ROOT=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
OUT=${KEEL_BUILD:-$ROOT/build}/render-bottom-test
rm -rf "$OUT" && mkdir -p "$OUT"
R="$KEEL_BIN/keel-render"
export LIBGL_ALWAYS_SOFTWARE=1

printf 'duration_s = 10\n[initial]\ndepth_m = 50\n' >"$OUT/d50.toml"
"$KEEL_BIN/keel" batch --scenario "$OUT/d50.toml" --out "$OUT/d50.csv" --quiet >/dev/null
check "keel batch: the boat at 50 m" test -s "$OUT/d50.csv"
/usr/bin/python3 - "$OUT/map.png" <<'PY'
import sys
import numpy as np
from PIL import Image
n = 100  # even: the origin lies between pixels 49 and 50
y, x = np.mgrid[0:n, 0:n]
v = np.exp(-((x - 52.0) ** 2 + (y - 47.0) ** 2) / (2 * 12.0 ** 2))  # the peak a little north-east
Image.fromarray((v * 255).round().astype(np.uint8), "L").save(sys.argv[1])
PY
shot() {  # name, args...
  local name=$1
  shift
  if "$R" --view chase --state "$OUT/d50.csv" --at 5 --sea-state 4 --bottom-depth 90 --screenshot "$OUT/$name.png" "$@" \
    >"$OUT/$name.json" 2>"$OUT/$name.err"; then
    ok "keel-render $name"
  else
    nok "keel-render $name: $(head -c 300 "$OUT/$name.err")"
  fi
}
shot flat
shot hill --bottom-heightmap "$OUT/map.png" --bottom-cell 4 --bottom-relief 30
"$R" --view chase --state "$OUT/d50.csv" --at 5 --bottom-heightmap "$OUT/d50.toml" --screenshot "$OUT/bad.png" \
  >/dev/null 2>"$OUT/bad.err"
rc=$?
check "a heightmap that is not a PNG is refused naming the file (rc $rc): $(head -c 200 "$OUT/bad.err")" \
  test $rc -ne 0 -a ! -e "$OUT/bad.png" -a -n "$(grep -F "$OUT/d50.toml" "$OUT/bad.err")"

tap_run /usr/bin/python3 - "$OUT" <<'PY'
import json, sys
import numpy as np
from PIL import Image
out = sys.argv[1]
def tap(ok, what):
    print(("ok - " if ok else "not ok - ") + what)
flat, hill = (json.load(open(f"{out}/{n}.json")) for n in ("flat", "hill"))
v = np.asarray(Image.open(f"{out}/map.png").convert("L")).astype(float) / 255.0
h, w = v.shape
cell = 4.0
fc, fr = hill["east_m"] / cell + 0.5 * (w - 1), 0.5 * (h - 1) - hill["north_m"] / cell
c0, r0 = int(fc), int(fr)
u, t = fc - c0, fr - r0
val = (1 - t) * ((1 - u) * v[r0, c0] + u * v[r0, c0 + 1]) + t * ((1 - u) * v[r0 + 1, c0] + u * v[r0 + 1, c0 + 1])
want = 90.0 - 30.0 * val
tap(abs(flat["bottom_depth_m"] - 90.0) < 1e-9 and abs(hill["bottom_depth_m"] - want) < 1e-5,
    f"bottom under the own ship: {flat['bottom_depth_m']:.3f} m flat, {hill['bottom_depth_m']:.3f} m over the hill "
    f"(the map's bilinear value {val:.4f} -> {want:.3f} m)")
a = np.asarray(Image.open(f"{out}/flat.png").convert("RGB")).astype(float)
b = np.asarray(Image.open(f"{out}/hill.png").convert("RGB")).astype(float)
H = a.shape[0]
fa, fb = a[H - H // 4:, :, 2].mean(), b[H - H // 4:, :, 2].mean()
tap(fb < fa - 1.0, f"the hill's sand is nearer: bottom quarter's blue {fb:.1f} over the hill vs {fa:.1f} flat")
PY
