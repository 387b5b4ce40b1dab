#!/usr/bin/env bash
# keel import-uuvmodel on the appendix text extracted from the thesis reproduces the
# shipped vehicle files (every [appendix] and [stations] line, value, unit and source).
# The thesis text is in the repository: tests/dynamics/data/thesis-appendices-a-b.md is a
# verbatim excerpt of its Appendices A and B (its first lines say where from).
set -uo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 11
root=${KEEL_ROOT:?}
keel=${KEEL_BIN:?}/keel
thesis=$root/tests/dynamics/data/thesis-appendices-a-b.md
[[ -f $thesis ]] || bail "the thesis excerpt $thesis"
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'

section() {  # the [appendix] and [stations] lines of a vehicle file
  awk '/^\[/ { keep = ($0 == "[appendix]" || $0 == "[stations]") } keep' "$1"
}

for pair in "A:SUBOFFmodel.H:suboff.toml:Appendix A (SUBOFFmodel.H):DARPA SUBOFF (Appendix A)" \
            "B:SSNmodel.H:ssn-appendix-b.toml:Appendix B (SSNmodel.H):Generic SSN, Appendix B as published"; do
  IFS=: read -r app hfile vfile label name <<<"$pair"
  "$root/tools/import/extract_appendix.sh" "$thesis" "$app" >"$tmp/$hfile"
  if cmp -s "$tmp/$hfile" "$root/tests/dynamics/data/$hfile"; then
    ok "appendix $app extracted from the thesis text equals tests/dynamics/data/$hfile"
  else
    nok "appendix $app extracted from the thesis text differs from tests/dynamics/data/$hfile"
  fi
  if "$keel" import-uuvmodel "$tmp/$hfile" --name "$name" --label "$label" --out "$tmp/$vfile"; then
    ok "import-uuvmodel appendix $app"
  else
    nok "import-uuvmodel appendix $app"
    continue
  fi
  if diff <(section "$tmp/$vfile") <(section "$root/config/vehicles/$vfile") >"$tmp/diff"; then
    ok "appendix $app import reproduces config/vehicles/$vfile"
  else
    nok "appendix $app import differs from config/vehicles/$vfile"
    head -20 "$tmp/diff"
  fi
  # The shipped file is the import byte for byte, followed only by Keel's own sections
  # (e.g. [periscope], which the legacy files do not have): never a changed imported line.
  n=$(stat -c %s "$tmp/$vfile")
  if head -c "$n" "$root/config/vehicles/$vfile" | cmp -s - "$tmp/$vfile" &&
     ! tail -c "+$((n + 1))" "$root/config/vehicles/$vfile" | grep -qxE '\[(appendix|stations)\]'; then
    ok "appendix $app import is config/vehicles/$vfile byte for byte (Keel's own sections after it)"
  else
    nok "appendix $app import is not config/vehicles/$vfile byte for byte"
  fi
  if "$keel" check-config "$tmp/$vfile" >/dev/null; then
    ok "imported appendix $app passes check-config"
  else
    nok "imported appendix $app fails check-config"
  fi
done
# A broken legacy file is refused with its line.
printf 'const double a = 1.0;\nconst double b = a * nope;\n' >"$tmp/bad.H"
out=$("$keel" import-uuvmodel "$tmp/bad.H" 2>&1)
rc=$?
if [[ $rc -eq 3 && $out == *"bad.H:2: b: unknown name \"nope\""* ]]; then
  ok "import-uuvmodel names the bad line (exit 3)"
else
  nok "import-uuvmodel on a bad file: rc $rc: $out"
fi
