#!/usr/bin/env bash
# tools/plot (issue 13, Deliver 4): a keel batch CSV becomes one PNG with the plan track,
# depth/pitch, surfaces and rpm; the picture is not blank and has the track's colour where
# the track is; a bad CSV is refused with one line naming file:line (exit 3).
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
plan 8  # 5 shell checks, 3 from the picture block
keel=${KEEL_BIN:?}/keel
root=${KEEL_ROOT:?}
tmp=$(mktemp -d /tmp/keel-plot.XXXXXX)
at_exit 'rm -rf "$tmp"'
(cd "$root" && "$keel" batch --scenario config/scenarios/turning-circle-20deg-150rpm.toml --out "$tmp/tc.csv" --quiet >/dev/null)
"$root/tools/plot" "$tmp/tc.csv" -o "$tmp/tc.png" 2>"$tmp/err"
check "tools/plot run.csv -o out.png exits 0 ($(head -c 200 "$tmp/err"))" test $? -eq 0
check "out.png is a PNG" test "$(head -c 8 "$tmp/tc.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a
tap_run /usr/bin/python3 - "$tmp/tc.png" <<'PY'
import sys
import matplotlib.image as mpimg
im = mpimg.imread(sys.argv[1])
h, w = im.shape[:2]
# The plan view (left ~40 %) holds the circle drawn in matplotlib's tab:blue (31,119,180).
left = im[:, : int(0.42 * w), :3]
blue = ((abs(left[..., 0] - 31 / 255) < 0.08) & (abs(left[..., 1] - 119 / 255) < 0.08) & (abs(left[..., 2] - 180 / 255) < 0.08)).sum()
nonwhite = (im[..., :3].sum(axis=2) < 2.9).mean()
print(("ok - " if w >= 1000 and h >= 700 else "not ok - ") + "picture is %dx%d" % (w, h))
print(("ok - " if blue > 2000 else "not ok - ") + "the plan view shows the track (%d track-coloured pixels)" % blue)
print(("ok - " if 0.03 < nonwhite < 0.6 else "not ok - ") + "not blank, not solid (%.1f %% drawn)" % (100 * nonwhite))
PY
printf 't_s,depth_m\n0,1\n' >"$tmp/short.csv"
"$root/tools/plot" "$tmp/short.csv" -o "$tmp/x.png" 2>"$tmp/err"
rc=$?
check "a CSV without the columns: exit 3, one line naming file:1 ($(cat "$tmp/err"))" \
  test "$rc" -eq 3 -a "$(wc -l <"$tmp/err")" -eq 1 -a -n "$(grep "short.csv:1: missing column" "$tmp/err")"
head -3 "$tmp/tc.csv" >"$tmp/bad.csv"
echo "1,2,3" >>"$tmp/bad.csv"
"$root/tools/plot" "$tmp/bad.csv" -o "$tmp/x.png" 2>"$tmp/err"
check "a short row: exit 3 naming file:4" test $? -eq 3 -a -n "$(grep "bad.csv:4: 3 cells" "$tmp/err")"
"$root/tools/plot" --help >"$tmp/help" 2>&1
check "tools/plot --help exits 0 and names -o" test $? -eq 0 -a -n "$(grep -- "-o" "$tmp/help")"
exit $((fails > 0))
