#!/usr/bin/env bash
# keel-trials (issue 14): each shipped vehicle's standard trials, the figures in
# docs/trials/ current, the JSON complete; a triggered zig-zag scenario through the kernel
# agrees with keel-trials and replays to the same state hash; check-config names a reversed
# rudder coefficient and one that can never act.
set -uo pipefail
. "$(dirname "$0")/../lib/tap.sh"
root=${KEEL_ROOT:?}
bin=${KEEL_BIN:?}
vehicles=(ssn suboff ssn-appendix-b)
plan $((3 * ${#vehicles[@]} + 6))
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
cd "$root" || bail "no KEEL_ROOT"

for v in "${vehicles[@]}"; do
  "$bin/keel-trials" --vehicle "config/vehicles/$v.toml" --json "$tmp/$v.json" >"$tmp/$v.txt" 2>"$tmp/$v.err"
  rc=$?
  check "keel-trials $v: exit 0 ($(head -c 200 "$tmp/$v.err"))" test "$rc" -eq 0
  check "docs/trials/$v.txt is keel-trials' current output (regenerate: docs/trials/README.md)" \
    cmp -s "$tmp/$v.txt" "docs/trials/$v.txt"
  tap_run /usr/bin/python3 - "$tmp/$v.json" "$v" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
need = {"turning_circle": ["advance_90_m", "transfer_90_m", "tactical_diameter_m", "steady_diameter_L",
                           "speed_loss_pct", "drift_angle_deg"],
        "zig_zag_10_10": ["first_overshoot_deg", "first_overshoot_time_s", "second_overshoot_deg"],
        "zig_zag_20_20": ["first_overshoot_deg", "second_overshoot_deg"],
        "vertical_zig_zag": ["first_pitch_overshoot_deg", "first_depth_overshoot_m"],
        "pull_out": ["residual_yaw_rate_dps"]}
missing = [f"{k}.{f}" for k, fs in need.items() for f in fs if not isinstance(j.get(k, {}).get(f), (int, float))]
tc = j["turning_circle"]
sane = tc["tactical_diameter_m"] > 0 and tc["advance_90_m"] > 0 and len(j["spiral"]) >= 15 and j["faults"] == 0
print(("ok" if not missing and sane else "not ok") + f" - {sys.argv[2]}: JSON has every standard figure, positive diameters, a spiral (missing {missing})")
PY
done

# The SSN's figures are a submarine's (docs/trials/README.md).
tap_run /usr/bin/python3 - "$tmp/ssn.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
tc = j["turning_circle"]
ok = 4.0 <= tc["tactical_diameter_L"] <= 9.0 and 25.0 <= tc["speed_loss_pct"] <= 55.0 and abs(j["pull_out"]["residual_yaw_rate_dps"]) < 0.01
print(("ok" if ok else "not ok") + f" - SSN: tactical diameter {tc['tactical_diameter_L']:.2f} L (4..9), speed loss {tc['speed_loss_pct']:.1f} % (25..55), stable pull-out")
PY

# The zig-zag scenario (triggered orders through the kernel) agrees with keel-trials.
"$bin/keel" batch --quiet --check --scenario config/scenarios/zigzag-20-20-150rpm.toml \
  --out "$tmp/zz.csv" --log "$tmp/zz.log" >"$tmp/zz.json" 2>"$tmp/zz.err"
rc=$?  # taken before the message: a command substitution there would reset $?
check "zig-zag 20/20 scenario passes its checks (rc $rc $(grep -m1 FAIL "$tmp/zz.err"))" test "$rc" -eq 0
tap_run /usr/bin/python3 - "$tmp/zz.csv" "$tmp/ssn.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
j = json.load(open(sys.argv[2]))["zig_zag_20_20"]
first = max(float(r["heading_deg"]) for r in rows if 32 <= float(r["t_s"]) <= 120) - 110.0
second = 70.0 - min(float(r["heading_deg"]) for r in rows if 121 <= float(r["t_s"]) <= 222)
ok = abs(first - j["first_overshoot_deg"]) < 0.1 and abs(second - j["second_overshoot_deg"]) < 0.1
print(("ok" if ok else "not ok") + f" - scenario overshoots {first:.2f} / {second:.2f} deg vs keel-trials {j['first_overshoot_deg']:.2f} / {j['second_overshoot_deg']:.2f} (0.1)")
PY
"$bin/keel" replay --quiet "$tmp/zz.log" >"$tmp/replay.json" 2>"$tmp/replay.err"
rc=$?
check "the triggered scenario replays from its log to the same state hash (rc $rc $(head -c 200 "$tmp/replay.err"))" \
  test "$rc" -eq 0 -a -n "$(grep -o '"state_hash":"[0-9a-f]*"' "$tmp/zz.json")" -a "$(grep -o '"state_hash":"[0-9a-f]*"' "$tmp/replay.json")" = "$(grep -o '"state_hash":"[0-9a-f]*"' "$tmp/zz.json")"

# check-config names a reversed rudder coefficient and one that can never act.
sed 's/^N_uu_delta_rs = { value = 0.018002539905,/N_uu_delta_rs = { value = -0.018002539905,/' \
  config/vehicles/suboff.toml >"$tmp/reversed.toml"
"$bin/keel" check-config "$tmp/reversed.toml" >/dev/null 2>"$tmp/rev.err"
rc=$?
check "check-config refuses a reversed N_uu_delta_rs naming key and rule (rc $rc: $(head -c 160 "$tmp/rev.err"))" \
  grep -q "appendix.N_uu_delta_rs: rule right rudder yaws the bow to starboard" "$tmp/rev.err"
sed 's/^X_uu_delta_b_delta_b = { value = 0.0,/X_uu_delta_b_delta_b = { value = -0.004,/' \
  config/vehicles/suboff.toml >"$tmp/unusable.toml"
"$bin/keel" check-config "$tmp/unusable.toml" >/dev/null 2>"$tmp/unusable.err"
rc=$?
check "check-config warns (exit $rc, 0 expected) that X_uu_delta_b_delta_b can never act" \
  test "$rc" -eq 0 -a -n "$(grep 'appendix.X_uu_delta_b_delta_b: warning: is -0.004 but can never act' "$tmp/unusable.err")"
