#!/usr/bin/env bash
# keel batch --tracks (issue 13, Deliver 4: weapon tracks in the plots): the torpedo attack
# writes one row per weapon in flight and per contact per output interval; the torpedo's track
# starts at the own ship when it is fired and ends on the merchant when it hits; the contact
# runs its scenario course and speed; a marking from a file reaches the CSV as one clean cell;
# tools/plot draws the weapon track in the plan view; an unwritable path fails naming it.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
plan 10  # 3 shell checks, 7 from the tracks and picture blocks
keel=${KEEL_BIN:?}/keel
root=${KEEL_ROOT:?}
tmp=$(mktemp -d /tmp/keel-tracks.XXXXXX)
at_exit 'rm -rf "$tmp"'
# The torpedo attack, with a marking that carries a comma and a quote (a cell breaker).
sed 's/^marking = "MERCHANT"/marking = "MER,CH\\"NT"/' "$root/config/scenarios/torpedo-attack.toml" >"$tmp/ta.toml"
(cd "$root" && "$keel" batch --scenario "$tmp/ta.toml" --out "$tmp/run.csv" --tracks "$tmp/tracks.csv" --quiet \
  >"$tmp/sum.json" 2>"$tmp/err")
check "keel batch --scenario torpedo-attack --tracks exits 0 ($(head -c 200 "$tmp/err"))" test $? -eq 0
tap_run /usr/bin/python3 - "$tmp/run.csv" "$tmp/tracks.csv" <<'PY'
import csv, math, sys
own = {round(float(r["t_s"]), 3): r for r in csv.DictReader(open(sys.argv[1]))}
rows = list(csv.reader(open(sys.argv[2])))
hdr = rows[0]
want = "t_s,id,kind,marking,north_m,east_m,depth_m,heading_deg,speed_mps,destroyed".split(",")
print(("ok - " if hdr == want else "not ok - ") + "header is %s" % ",".join(hdr))
body = [dict(zip(hdr, r)) for r in rows[1:]]
cells_ok = all(len(r) == len(hdr) for r in rows[1:])
marks = {r["marking"] for r in body if r["kind"] == "contact"}
print(("ok - " if cells_ok and marks == {"MER_CH_NT"} else "not ok - ") +
      "every row has %d cells; the marking is one clean cell (%s)" % (len(hdr), sorted(marks)))
torp = [r for r in body if r["kind"] == "torpedo"]
merch = {round(float(r["t_s"]), 3): r for r in body if r["kind"] == "contact"}
if not torp:
    print("not ok - torpedo rows (none)"); print("not ok - torpedo end"); print("not ok - contact course")
    sys.exit(0)
t0 = round(float(torp[0]["t_s"]), 3)
o = own[t0]
d0 = math.hypot(float(torp[0]["north_m"]) - float(o["north_m"]), float(torp[0]["east_m"]) - float(o["east_m"]))
ts = [float(r["t_s"]) for r in torp]
steady = all(abs(b - a - 1.0) < 1e-6 for a, b in zip(ts, ts[1:]))
print(("ok - " if 41 <= t0 <= 43 and d0 < 60 and steady and len(torp) > 150 else "not ok - ") +
      "the torpedo's track starts at the own ship when fired (t %.1f s, %.1f m off) and has a row every second (%d rows)" % (t0, d0, len(torp)))
te = round(float(torp[-1]["t_s"]), 3)
m = merch[te]
de = math.hypot(float(torp[-1]["north_m"]) - float(m["north_m"]), float(torp[-1]["east_m"]) - float(m["east_m"]))
# 55 kn = 28.3 m/s: within one output interval of the hit the torpedo is at most ~30 m short.
print(("ok - " if de < 40 and 240 < te < 300 else "not ok - ") +
      "the torpedo's last row is on the merchant (t %.0f s, %.1f m from it)" % (te, de))
m0, m1 = merch[10.0], merch[200.0]
v = math.hypot(float(m1["north_m"]) - float(m0["north_m"]), float(m1["east_m"]) - float(m0["east_m"])) / 190.0
crs = math.degrees(math.atan2(float(m1["east_m"]) - float(m0["east_m"]), float(m1["north_m"]) - float(m0["north_m"])))
print(("ok - " if abs(v - 12 * 0.514444) < 0.01 and abs(crs - 90) < 0.1 and abs(float(m0["speed_mps"]) - 6.173) < 0.01
       else "not ok - ") + "the merchant runs its scenario course and speed (%.2f deg, %.3f m/s)" % (crs, v))
dest = [r for r in body if r["kind"] == "contact" and r["destroyed"] == "1"]
print(("ok - " if dest and float(dest[0]["t_s"]) >= te else "not ok - ") +
      "the merchant shows destroyed from the hit on (%s s)" % (dest[0]["t_s"] if dest else "never"))
PY
"$root/tools/plot" "$tmp/run.csv" --tracks "$tmp/tracks.csv" -o "$tmp/ta.png" 2>"$tmp/err"
check "tools/plot --tracks exits 0 ($(head -c 200 "$tmp/err"))" test $? -eq 0
tap_run /usr/bin/python3 - "$tmp/ta.png" <<'PY'
import sys
import matplotlib.image as mpimg
im = mpimg.imread(sys.argv[1])
w = im.shape[1]
left = im[:, : int(0.42 * w), :3]
# The torpedo is drawn in matplotlib's tab:red (214,39,40).
red = ((abs(left[..., 0] - 214 / 255) < 0.08) & (abs(left[..., 1] - 39 / 255) < 0.08) & (abs(left[..., 2] - 40 / 255) < 0.08)).sum()
print(("ok - " if red > 400 else "not ok - ") + "the plan view shows the torpedo's track (%d torpedo-coloured pixels)" % red)
PY
(cd "$root" && "$keel" batch --scenario config/scenarios/torpedo-attack.toml --tracks "$tmp/no/such/dir/t.csv" --quiet \
  >/dev/null 2>"$tmp/err")
rc=$?
check "an unwritable --tracks path: non-zero exit, one line naming it (rc $rc: $(head -c 200 "$tmp/err"))" \
  test "$rc" -ne 0 -a -n "$(grep "no/such/dir/t.csv" "$tmp/err")"
exit $((fails > 0))
