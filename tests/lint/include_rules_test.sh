#!/usr/bin/env bash
# The layering rules (docs/layering.md, tools/lint/check_includes.py) catch a wrong include:
# a copy of the tree's sources passes, then each deliberately wrong include, added to the
# copy one at a time, makes `tools/lint.sh` (the include step of make lint) fail naming the
# file, the line and the rule. The tree itself is never touched.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
root=${KEEL_ROOT:?}
# file | the wrong include | a word of the rule it must name
cases=(
  'kernel/kernel.cpp|#include "config/toml_reader.hpp"|the kernel reads no files'
  'kernel/crew/arbiter.hpp|#include "app/topology.hpp"|kernel may include'
  'dynamics/model.hpp|#include "kernel/kernel.hpp"|nothing of Keel'
  'hal/can/can_bus.cpp|#include "net/dds/cdds.hpp"|hal and net never include each other'
  'net/dis/pdu.cpp|#include "hal/can/can_port.hpp"|hal and net never include each other'
  'net/dis/pdu.cpp|#include <linux/can.h>|only hal/can/'
  'panels_can/codec.cpp|#include <dds/dds.h>|only net/dds/'
  'app/topology.cpp|#include "net/idl/master_state.h"|idlc-generated'
  'config/scenario.cpp|#include "kernel/kernel.hpp"|plain-data headers'
  'app/summary.cpp|#include "tools/keel-render/scene.hpp"|nothing includes tools/'
  'tools/keel-listen/main.cpp|#include "tools/keel-render/scene.hpp"|only its own folder'
  'tools/keel-render/main.cpp|#include "kernel/kernel.hpp"|only through DDS'
)
plan $((2 + 3 * ${#cases[@]}))
tmp=$(mktemp -d)
at_exit 'rm -rf "$tmp"'
# A copy of what the rules read (sources, headers) and the lint scripts.
mkdir -p "$tmp/t" && (cd "$root" && tar cf - --exclude=build --exclude='build-*' io kernel hal dynamics net \
  panels_can config app tests tools) | tar xf - -C "$tmp/t" || bail "cannot copy the tree into $tmp"
out=$(KEEL_LINT_CHECKS=includes bash "$tmp/t/tools/lint.sh" 2>&1)
rc=$?
check "the copy of the tree passes the include rules (exit 0)" test "$rc" -eq 0
check "... and says so: ok - include rules" grep -q '^ok - include rules' <<<"$out"
for c in "${cases[@]}"; do
  IFS='|' read -r file inc rule <<<"$c"
  [[ -f $tmp/t/$file ]] || bail "$file is not in the tree (the case list is stale)"
  cp "$tmp/t/$file" "$tmp/saved"
  # The wrong include goes after the file's last include (its line number is then known).
  last=$(grep -n '^#include' "$tmp/t/$file" | tail -1 | cut -d: -f1)
  sed -i "${last}a\\$inc" "$tmp/t/$file"
  line=$((last + 1))
  out=$(KEEL_LINT_CHECKS=includes bash "$tmp/t/tools/lint.sh" 2>&1)
  rc=$?
  check "$file + $inc: lint fails (exit $rc)" test "$rc" -ne 0
  check "... naming $file:$line and the include" grep -qF "$file:$line: $inc" <<<"$out"
  check "... and the rule ($rule)" grep -qF "$rule" <<<"$(grep -F "$file:$line:" <<<"$out")"
  cp "$tmp/saved" "$tmp/t/$file"  # one wrong include at a time
done
