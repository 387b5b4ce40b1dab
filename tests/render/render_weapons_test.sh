#!/usr/bin/env bash
# Own weapons and their tracks in keel-render's plan view (issue 12 Deliver 5), from both
# sources: a keel batch --tracks CSV and a live keel run over DDS (the master state's weapons
# readout, MasterState_ weapons.flights). The torpedo-attack scenario: tube 1 fired at 41 s on
# the TDC's course, the torpedo hits the merchant at ~261 s.
#  - CSV, t = 300 s: the torpedo's colour lies along its whole track from the launch point to
#    the hit, and its track ends on the merchant; without --tracks none of it is there
#  - CSV, t = 120 s: the torpedo is in flight, drawn where its row puts it
#  - DDS, t = 48 s: the renderer beside keel run lists the torpedo in flight and draws its
#    track where the batch run (the same deterministic kernel) had it
source "$(dirname "$0")/../net/dds_lib.sh"
dds_enter_netns "$@"
plan 12  # batch + 4 pictures, 7 pixel and JSON checks
T=$(dds_tmp)
R="$KEEL_BIN/keel-render"
export LIBGL_ALWAYS_SOFTWARE=1
SC="$KEEL_ROOT/config/scenarios/torpedo-attack.toml"

"$KEEL_BIN/keel" batch --scenario "$SC" --out "$T/run.csv" --tracks "$T/tracks.csv" --quiet >/dev/null
check "keel batch torpedo-attack.toml writes the own ship and the tracks" test -s "$T/run.csv" -a -s "$T/tracks.csv"
# The live run first (it takes ~50 s of real time); the CSV pictures meanwhile.
dds_start "$KEEL_BIN/keel" run --scenario "$SC" --dds --no-realtime --quiet --duration 52 >"$T/live.json" 2>"$T/live.err"
kp=$DDS_PID
"$R" --view plan --plan-range 500 --at 48 --screenshot "$T/live.png" --timeout 90 >"$T/live.jsonl" 2>"$T/live-r.err" &
rp=$!
shot() {  # name, args...
  local name=$1
  shift
  if "$R" --view plan --state "$T/run.csv" --screenshot "$T/$name.png" "$@" >"$T/$name.json" 2>"$T/$name.err"; then
    ok "keel-render $name"
  else
    nok "keel-render $name: $(head -c 300 "$T/$name.err")"
  fi
}
shot hit --tracks "$T/tracks.csv" --at 300 --plan-range 6500
shot bare --at 300 --plan-range 6500
shot running --tracks "$T/tracks.csv" --at 120 --plan-range 6500
wait "$rp"
check "keel-render beside keel run: a plan screenshot at t = 48 s $(head -c 300 "$T/live-r.err")" test -s "$T/live.jsonl"
wait "$kp"

tap_run /usr/bin/python3 - "$T" <<'PY'
import csv, json, math, sys
import numpy as np
from PIL import Image
t = sys.argv[1]
TORPEDO = np.array([255, 153, 25])  # scene.cpp: own torpedo (1.0, 0.6, 0.1), opaque
def tap(ok, what):
    print(("ok - " if ok else "not ok - ") + what)
def load(name, meta_file=None):
    try:
        im = np.asarray(Image.open(f"{t}/{name}.png").convert("RGB")).astype(int)
        meta = json.loads(open(meta_file or f"{t}/{name}.json").readline())
        return im, meta
    except Exception as e:
        return None, {"error": str(e)}
rows = list(csv.DictReader(open(f"{t}/tracks.csv")))
torp = [r for r in rows if r["kind"] == "torpedo"]
merchant = [r for r in rows if r["marking"] == "MERCHANT"]
def xy(meta, n, e, range_m):
    h, w = meta["height"], meta["width"]
    ppm = (h / 2) / range_m
    return w / 2 + (e - meta["east_m"]) * ppm, h / 2 - (n - meta["north_m"]) * ppm
def coloured(im, x, y, r=3):
    xi, yi = int(round(x)), int(round(y))
    patch = im[max(0, yi - r):yi + r + 1, max(0, xi - r):xi + r + 1].reshape(-1, 3)
    return bool((np.abs(patch - TORPEDO) < 40).all(axis=1).any())
def along(im, meta, pts, range_m, n=40):
    # n points evenly spaced along the polyline pts (north, east) by run length.
    seg = [math.dist(pts[i], pts[i + 1]) for i in range(len(pts) - 1)]
    total, hits, out = sum(seg), 0, []
    for k in range(n + 1):
        s, i = total * k / n, 0
        while i < len(seg) - 1 and s > seg[i]:
            s -= seg[i]
            i += 1
        u = s / seg[i] if seg[i] > 0 else 0
        p = (pts[i][0] + u * (pts[i + 1][0] - pts[i][0]), pts[i][1] + u * (pts[i + 1][1] - pts[i][1]))
        ok = coloured(im, *xy(meta, p[0], p[1], range_m))
        hits += ok
    return hits, n + 1, total
# The track from the launch point: the own ship where it was at launch (41 s), then the rows.
own = {round(float(r["t_s"]), 3): r for r in csv.DictReader(open(f"{t}/run.csv"))}
launch = own.get(41.0) or own[min(own, key=lambda k: abs(k - 41.0))]
pts = [(float(launch["north_m"]), float(launch["east_m"]))] + [(float(r["north_m"]), float(r["east_m"])) for r in torp]
im, m = load("hit")
if im is not None:
    hits, n, total = along(im, m, pts, 6500)
    tap(hits == n, f"t = 300 s: the torpedo's colour along its track from launch to the hit ({hits}/{n} points, {total:.0f} m run)")
    tap(m.get("own_weapons") == 1 and m.get("own_weapons_in_flight") == 0,
        f"t = 300 s: one own weapon, no longer in flight ({m.get('own_weapons')}, {m.get('own_weapons_in_flight')})")
    dead = [r for r in merchant if r["destroyed"] == "1"] or merchant[-1:]
    tn, te = float(dead[0]["north_m"]), float(dead[0]["east_m"])
    tap(coloured(im, *xy(m, tn, te, 6500), r=4), f"the track ends on the merchant (destroyed at {dead[0]['t_s']} s, {tn:.0f} N {te:.0f} E)")
else:
    for _ in range(3):
        tap(False, f"hit picture missing {m}")
bare, mb = load("bare")
if bare is not None:
    hits, n, _ = along(bare, mb, pts, 6500)
    tap(hits == 0, f"control: without --tracks no torpedo colour along that line ({hits}/{n})")
else:
    tap(False, f"bare picture missing {mb}")
run_im, mr = load("running")
if run_im is not None:
    r120 = min(torp, key=lambda r: abs(float(r["t_s"]) - 120.0))
    tap(mr.get("own_weapons_in_flight") == 1 and coloured(run_im, *xy(mr, float(r120["north_m"]), float(r120["east_m"]), 6500), r=6),
        f"t = 120 s: the torpedo in flight where its row puts it ({float(r120['north_m']):.0f} N {float(r120['east_m']):.0f} E)")
else:
    tap(False, f"running picture missing {mr}")
live, ml = load("live", f"{t}/live.jsonl")
if live is not None:
    tap(ml.get("own_weapons_in_flight") == 1, f"DDS, t = 48 s: the torpedo in flight from the master state ({ml.get('own_weapons')} own weapons)")
    early = [(float(r["north_m"]), float(r["east_m"])) for r in torp if 43.0 <= float(r["t_s"]) <= 47.0]
    found = sum(coloured(live, *xy(ml, n, e, 500), r=4) for n, e in early)
    tap(len(early) >= 4 and found == len(early),
        f"DDS: its track where the batch run had it at 43..47 s ({found}/{len(early)} points)")
else:
    tap(False, f"live picture missing {ml}")
    tap(False, "live picture missing")
PY
