#!/usr/bin/env bash
# Issue 10: the weapons scenarios decide alike in batch and replay (scenario contacts enter as
# DIS Entity State inputs, logged, so a replay needs no scenario and gets the same state hash
# and the same detonations), and bad weapons input names file:line: key.
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 8
root=${KEEL_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
keel=${KEEL_BIN:?}/keel
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/keel-weapons.XXXXXX)
at_exit 'rm -rf "$tmp"'
cd "$root" || bail "cannot cd to $root"

for s in torpedo-attack harpoon-strike; do
  "$keel" batch --scenario "config/scenarios/$s.toml" --log "$tmp/$s.log" >"$tmp/$s.batch.json" 2>/dev/null
  "$keel" replay "$tmp/$s.log" >"$tmp/$s.replay.json" 2>/dev/null
  tap_run $py - "$tmp/$s.batch.json" "$tmp/$s.replay.json" "$s" <<'PY'
import json, sys
b = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
r = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
name = sys.argv[3]
ok = b['state_hash'] == r['state_hash'] and not r.get('replay_diverged') and r.get('replay_checked_ticks', 0) == b['ticks']
print(('ok - ' if ok else 'not ok - ') + '%s: replay of the batch log has the same state hash (%s vs %s), not diverged'
      % (name, b['state_hash'], r['state_hash']))
bd, rd = b['weapons']['detonations'], r['weapons']['detonations']
ok = bd == rd and len(bd) == 1 and bd[0]['result'] == 'entity_impact'
print(('ok - ' if ok else 'not ok - ') + '%s: the replay has the same detonation (%s)' % (name, rd))
PY
done

# A mission with too few waypoints: file:line: key.
head -30 config/missions/strike-1.toml >"$tmp/short.toml"
printf '[target]\nlat_deg = 37.35\nlon_deg = -76.35\nalt_m = 10\n' >>"$tmp/short.toml"
printf '[weapons]\nmissions = ["%s"]\n' "$tmp/short.toml" >"$tmp/keel.toml"
out=$("$keel" batch --config "$tmp/keel.toml" --scenario config/scenarios/torpedo-attack.toml 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && grep -q "short.toml:[0-9]*: waypoints: a mission has 8" <<<"$out"; then
  ok "a mission with 6 waypoints is refused naming file:line: waypoints (rc $rc)"
else
  nok "a mission with 6 waypoints is refused naming file:line: waypoints (rc $rc: $out)"
fi
# A scenario contact with a malformed entity type.
sed 's/entity_type = "1.3.0.17"/entity_type = "1.3.x"/' config/scenarios/torpedo-attack.toml >"$tmp/bad-contact.toml"
out=$("$keel" batch --scenario "$tmp/bad-contact.toml" 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && grep -q "bad-contact.toml:[0-9]*: contacts\[0\].entity_type" <<<"$out"; then
  ok "a contact's malformed entity type names file:line: contacts[0].entity_type"
else
  nok "a contact's malformed entity type names file:line: contacts[0].entity_type (rc $rc: $out)"
fi
# A torpedo file without a source on a figure.
sed 's/^lethal_radius = { value = 10.0, unit = "m", source = "[^"]*" }/lethal_radius = { value = 10.0, unit = "m" }/' \
  config/weapons/heavyweight-torpedo.toml >"$tmp/torpedo.toml"
sed "s|^torpedo = \".*\"|torpedo = \"$tmp/torpedo.toml\"|" config/vehicles/ssn.toml >"$tmp/ssn.toml"
out=$("$keel" batch --vehicle "$tmp/ssn.toml" --duration 1 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && grep -q "torpedo.toml:[0-9]*: torpedo.lethal_radius" <<<"$out"; then
  ok "a weapon figure without its source is refused naming file:line: torpedo.lethal_radius"
else
  nok "a weapon figure without its source is refused (rc $rc: $out)"
fi
# Contacts need DIS: they enter as Entity State PDUs.
printf '[dis]\nenabled = false\n' >"$tmp/nodis.toml"
out=$("$keel" batch --config "$tmp/nodis.toml" --scenario config/scenarios/torpedo-attack.toml 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && grep -q "torpedo-attack.toml:[0-9]*: contacts: scenario contacts enter as DIS Entity State PDUs" <<<"$out"; then
  ok "scenario contacts without DIS are a configuration error naming the scenario line"
else
  nok "scenario contacts without DIS are a configuration error (rc $rc: $out)"
fi
