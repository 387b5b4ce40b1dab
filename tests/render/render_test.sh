#!/usr/bin/env bash
# keel-render headless (EGL surfaceless, Mesa llvmpipe) on a keel batch track: pictures
# checked by pixel statistics against geometry, not golden images. Writes the pictures of
# docs/render/ into $KEEL_BUILD/render-test/ (tools/keel-render/README.md: make render-docs).
#  - periscope at periscope depth, sea states 2 and 6: sky above, sea below, the horizon on
#    the row the eye height and the earth's curvature put it (elevated +4 deg to clear the reticle)
#  - a contact 2 km off appears on the column its bearing puts it; after the boat turned it
#    moved by the heading change (turning the boat rotates the view)
#  - periscope lowered at 100 m: fog-coloured and darker than at 20 m; chase view at 50 m
#  - the carpet's edge: the colour step across it is below the image's own noise
#  - plan view: own ship, contacts and the torpedo's track where their positions put them
set -uo pipefail
source "$(dirname "$0")/../lib/tap.sh"
plan 44  # the track, 13 pictures, 30 pixel checks
: "${KEEL_BIN:?run through make test}"
ROOT=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
OUT=${KEEL_BUILD:-$ROOT/build}/render-test
rm -rf "$OUT" && mkdir -p "$OUT"
R="$KEEL_BIN/keel-render"
export LIBGL_ALWAYS_SOFTWARE=1  # llvmpipe, as on CI (no GPU)

"$KEEL_BIN/keel" batch --scenario "$ROOT/config/scenarios/periscope-depth.toml" --out "$OUT/pd.csv" --quiet >/dev/null
check "keel batch periscope-depth.toml writes the track" test -s "$OUT/pd.csv"
for d in 20 50 100; do
  printf 'duration_s = 10\n[initial]\ndepth_m = %s\n' "$d" >"$OUT/d$d.toml"
  "$KEEL_BIN/keel" batch --scenario "$OUT/d$d.toml" --out "$OUT/d$d.csv" --quiet >/dev/null
done

SHIP=ship,1900,1100,0,250,0
shot() {  # name, args...
  local name=$1
  shift
  if "$R" --screenshot "$OUT/$name.png" "$@" >"$OUT/$name.json" 2>"$OUT/$name.err"; then
    ok "keel-render $name"
  else
    nok "keel-render $name: $(head -c 300 "$OUT/$name.err")"
  fi
}
shot periscope-ss2 --state "$OUT/pd.csv" --at 40 --sea-state 2 --sea-seed 3 --contact "$SHIP"
shot periscope-ss6 --state "$OUT/pd.csv" --at 40 --sea-state 6 --sea-seed 3 --wind-from 200 --contact "$SHIP"
shot horizon-ss2 --state "$OUT/pd.csv" --at 40 --sea-state 2 --sea-seed 3 --scope-el 4
shot horizon-ss6 --state "$OUT/pd.csv" --at 40 --sea-state 6 --sea-seed 3 --scope-el 4
shot turn-0 --state "$OUT/pd.csv" --at 40 --sea-state 2 --contact "$SHIP"
shot turn-1 --state "$OUT/pd.csv" --at 120 --sea-state 2 --contact "$SHIP"
shot fog-20 --state "$OUT/d20.csv" --at 5 --sea-state 3 --scope-lowered
shot fog-100 --state "$OUT/d100.csv" --at 5 --sea-state 3 --scope-lowered
shot undersea-50 --view chase --state "$OUT/d50.csv" --at 5 --sea-state 4 --bottom-depth 90 --contact torpedo,70,25,47,200,0
shot carpet-edge --state "$OUT/pd.csv" --at 40 --sea-state 3 --carpet-radius 208 --zoom 6 --scope-el -2
# A surfaced contact beyond the own carpet gets a carpet of its own (the same waves about
# its waterline); without it the hull stands on the far ocean's flat geometry.
CC=ship,520,300,0,250,0
shot contact-carpet --state "$OUT/pd.csv" --at 40 --sea-state 6 --sea-seed 3 --wind-from 200 --zoom 6 \
  --carpet-radius 208 --contact "$CC"
shot contact-carpet-off --state "$OUT/pd.csv" --at 40 --sea-state 6 --sea-seed 3 --wind-from 200 --zoom 6 \
  --carpet-radius 208 --contact "$CC" --no-contact-carpets
shot plan --view plan --state "$OUT/pd.csv" --at 180 --plan-range 2000 --contact "$SHIP" \
  --contact torpedo,150,90,30,80,8 --contact submarine,-600,700,60,300,4

tap_run /usr/bin/python3 - "$OUT" <<'PY'
import json, math, sys
import numpy as np
from PIL import Image
out = sys.argv[1]
def load(n):
    im = np.asarray(Image.open(f"{out}/{n}.png").convert("RGB")).astype(float)
    meta = json.load(open(f"{out}/{n}.json"))
    return im, meta
def tap(ok, what):
    print(("ok - " if ok else "not ok - ") + what)
def focal(meta):
    return (meta["height"] / 2) / math.tan(math.radians(meta["fov_v_deg"]) / 2)
def horizon_row(im, x0, x1, y0, y1):
    # Scanning down columns x0..x1 from the sky: the first row darker than halfway between
    # the sky at the top of the range and the sea at its bottom (interpolated to a fraction).
    lum = im[y0:y1, x0:x1].mean(axis=(1, 2))
    mid = 0.5 * (lum[:10].mean() + np.median(lum[-40:]))
    i = int(np.argmax(lum < mid))
    frac = (lum[i - 1] - mid) / max(1e-9, lum[i - 1] - lum[i])
    return y0 + i - 1 + frac + 0.5

for n, tol in (("horizon-ss2", 2.0), ("horizon-ss6", 8.0)):
    im, m = load(n)
    h, w = im.shape[:2]
    cx, cy = w / 2, h / 2
    f = focal(m)
    expect = cy + f * math.tan(math.radians(m["view_pitch_deg"] + m["horizon_dip_deg"]))
    cols = (int(cx + 30), int(cx + 90))
    got = horizon_row(im, cols[0], cols[1], int(cy - 30), int(cy + 0.4 * h))
    tap(abs(got - expect) <= tol,
        f"{n}: horizon on row {got:.1f}, geometry (eye {m['eye_up_m']:.2f} m, dip {m['horizon_dip_deg']:.3f} deg, "
        f"elevation {m['view_pitch_deg']:.1f} deg) puts it on {expect:.1f} (+-{tol} px)")
    sky = im[int(expect - 60):int(expect - 10), cols[0]:cols[1]].reshape(-1, 3).mean(axis=0)
    sea = im[int(expect + 10):int(expect + 60), cols[0]:cols[1]].reshape(-1, 3).mean(axis=0)
    tap(sky[2] > sky[0] + 30 and sky.mean() > 150, f"{n}: sky above is bright and blue {sky.round()}")
    tap(sea.mean() < sky.mean() - 30, f"{n}: sea below is darker {sea.round()}")

for n in ("periscope-ss2", "periscope-ss6"):
    im, m = load(n)
    h, w = im.shape[:2]
    top = im[int(h * 0.15):int(h * 0.35), int(w * 0.40):int(w * 0.47)].reshape(-1, 3).mean(axis=0)
    bot = im[int(h * 0.65):int(h * 0.85), int(w * 0.40):int(w * 0.47)].reshape(-1, 3).mean(axis=0)
    tap(top[2] > top[0] and top.mean() > bot.mean() + 40, f"{n}: sky above {top.round()}, sea below {bot.round()}")
    tap(m["eye_above_wave_m"] > 0, f"{n}: periscope head {m['eye_above_wave_m']:.2f} m above the local wave")
# The rougher sea is the more textured.
s2 = load("periscope-ss2")[0][int(768 * .6):int(768 * .85), 300:480].std()
s6 = load("periscope-ss6")[0][int(768 * .6):int(768 * .85), 300:480].std()
tap(s6 > 1.25 * s2, f"sea state 6 is rougher than sea state 2 (pixel std {s6:.1f} vs {s2:.1f})")

# Turning: the contact sits on the column its bearing puts it, before and after the turn.
xs = []
for n in ("turn-0", "turn-1"):
    im, m = load(n)
    h, w = im.shape[:2]
    f = focal(m)
    brg = math.degrees(math.atan2(1100 - m["east_m"], 1900 - m["north_m"]))
    rel = math.radians((brg - m["view_heading_deg"] + 540) % 360 - 180)
    expect = w / 2 + f * math.tan(rel)
    band = im[int(h / 2 - 25):int(h / 2 - 3)]
    lum = band.mean(axis=2)
    dark = (lum < 90) & (lum > 15)  # the hull and superstructure against the sky (not the black mask)
    cols = np.where(dark.any(axis=0))[0]
    cols = cols[(cols > 60) & (cols < w - 60)]
    got = cols.mean() if len(cols) else -1
    xs.append((got, expect, m["heading_deg"]))
    tap(abs(got - expect) < 6, f"{n}: heading {m['heading_deg']:.1f}: contact at column {got:.1f}, its bearing "
        f"{brg:.1f} deg puts it at {expect:.1f}")
tap(xs[1][0] < xs[0][0] - 0.8 * (xs[1][2] - xs[0][2]) * focal(load("turn-0")[1]) * math.pi / 180, f"turning right {xs[1][2] - xs[0][2]:.1f} deg moved the contact left "
    f"{xs[0][0] - xs[1][0]:.0f} px")
a, b = load("turn-0")[0], load("turn-1")[0]
tap(np.abs(a - b).mean() > 1.0, f"the views differ after the turn (mean |diff| {np.abs(a - b).mean():.2f})")

# Fog: at 100 m the view is the fog colour and darker than at 20 m.
def inner(im):
    # Inside the eyepiece, clear of the reticle, its ticks and the text.
    h, w = im.shape[:2]
    cx, cy = w // 2, h // 2
    boxes = [im[cy - 150:cy - 30, cx - 200:cx - 30], im[cy - 150:cy - 30, cx + 30:cx + 200],
             im[cy + 30:cy + 150, cx - 200:cx - 30], im[cy + 30:cy + 150, cx + 30:cx + 200]]
    return np.concatenate([b.reshape(-1, 3) for b in boxes])
f20, f100 = inner(load("fog-20")[0]), inner(load("fog-100")[0])
m20, m100 = f20.mean(axis=0), f100.mean(axis=0)
tap(m100.mean() < 0.5 * m20.mean(), f"100 m ({m100.round(1)}) is darker than 20 m ({m20.round(1)})")
tap(m100[2] >= m100[0] and m100[1] >= m100[0] and f100.std(axis=0).max() < 12,
    f"100 m is fog-coloured: blue-green, uniform (std {f100.std(axis=0).round(1)})")
u, um = load("undersea-50")
tap(um["eye_above_wave_m"] < 0 and u.mean(axis=(0, 1))[2] > u.mean(axis=(0, 1))[0],
    f"chase view at 50 m is under water and blue-green {u.mean(axis=(0, 1)).round(1)}")
tap(u[300:600, 400:624].std() > 2.0, f"the own ship shows in the undersea fog (std {u[300:600, 400:624].std():.1f})")

# The carpet's edge (208 m from the mast, 6x): the colour step across it below the noise.
im, m = load("carpet-edge")
h, w = im.shape[:2]
f = focal(m)
dist = 208 - 8.0  # the carpet is centred on the hull, the mast 8 m forward
elev = -math.degrees(math.atan2(m["eye_up_m"], dist)) - math.degrees(dist / 6371000.0) / 2
y_edge = h / 2 + f * math.tan(math.radians(m["view_pitch_deg"] - elev))
x0, x1 = int(w * 0.30), int(w * 0.45)
rows = im[:, x0:x1].mean(axis=2).mean(axis=1)
# Brightness changes smoothly with the row (Fresnel toward grazing): fit each side and
# compare the two fits at the edge, against the rows' own scatter about their fit.
ya = np.arange(int(y_edge + 3), int(y_edge + 33))
yb = np.arange(int(y_edge - 33), int(y_edge - 2))
pa, pb = np.polyfit(ya, rows[ya], 2), np.polyfit(yb, rows[yb], 2)
step = abs(np.polyval(pa, y_edge) - np.polyval(pb, y_edge))
noise = np.concatenate([rows[ya] - np.polyval(pa, ya), rows[yb] - np.polyval(pb, yb)]).std()
pix_noise = im[int(y_edge + 3):int(y_edge + 33), x0:x1].mean(axis=2).std(axis=1).mean()
tap(step < noise,
    f"carpet edge on row {y_edge:.0f}: step {step:.2f} (row-mean scatter {noise:.2f}, pixel noise {pix_noise:.2f})")

# Plan view: own ship green at the centre, contacts where their positions put them.
im, m = load("plan")
h, w = im.shape[:2]
ppm = (h / 2) / 2000.0
def at(n_m, e_m):
    return int(h / 2 - (n_m - m["north_m"]) * ppm), int(w / 2 + (e_m - m["east_m"]) * ppm)
def near(y, x, colour, r=6):
    patch = im[max(0, y - r):y + r, max(0, x - r):x + r].reshape(-1, 3)
    return (np.abs(patch - np.array(colour)) < 60).all(axis=1).any()
tap(near(h // 2, w // 2, (102, 255, 127)), "plan: own ship at the centre")
tap(near(*at(1900, 1100), (230, 230, 76)), "plan: the ship where it is")
t = 180.0
tn, te = 150 + 8 * t * math.cos(math.radians(80)), 90 + 8 * t * math.sin(math.radians(80))
tap(near(*at(tn, te), (255, 153, 25)), "plan: the torpedo where it has run")
tap(near(*at((150 + tn) / 2, (90 + te) / 2), (0.6 * 255 + 0.4 * 8, 0.6 * 153 + 0.4 * 23, 0.6 * 25 + 0.4 * 41), 4),
    "plan: the torpedo's track behind it")
for n in ("periscope-ss2", "periscope-ss6", "undersea-50", "plan"):
    mm = load(n)[1]
    tap(mm["triangles"] >= 824 or n == "plan", f"{n}: {mm['triangles']} triangles")

# The contact's carpet: drawn once, and it changes the picture only about the contact's
# waterline (rows near the horizon, the columns its hull and carpet cover), nothing else.
(a, ma), (b, mb) = load("contact-carpet"), load("contact-carpet-off")
h, w = a.shape[:2]
d = np.abs(a - b).mean(axis=2)
ys, xs = np.nonzero(d)
horizon = h / 2  # elevation 0: the horizon is at the centre row, less its dip (< 5 px here)
tap(ma["contact_carpets"] == 1 and mb["contact_carpets"] == 0 and ma["triangles"] > mb["triangles"],
    f"a carpet under the surfaced contact 600 m off ({ma['contact_carpets']}, {ma['triangles']} vs {mb['triangles']} triangles)")
tap(len(ys) > 500 and ys.min() > horizon - 40 and ys.max() < horizon + 60,
    f"it changes {len(ys)} pixels, all about the waterline (rows {ys.min() if len(ys) else -1}..{ys.max() if len(ys) else -1}, "
    f"horizon {horizon:.0f})")
PY
[[ $? -eq 0 ]] || nok "pixel checks ran"
exit $((fails > 0))
