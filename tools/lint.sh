#!/usr/bin/env bash
# Keel's static checks (make lint; make test runs them through tests/lint/lint_test.sh):
# the layering rules over every #include of the tree (tools/lint/check_includes.py,
# docs/layering.md), cppcheck over every module, clang-tidy (.clang-tidy's small set) over
# every module source. Prints TAP lines (three) and exits non-zero when one is not ok.
# KEEL_LINT_FILES limits clang-tidy to the listed files; KEEL_LINT_CHECKS=includes runs
# the include rules alone (tests/lint/include_rules_test.sh).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
modules=(io kernel hal dynamics net panels_can config app)
existing=()
for m in "${modules[@]}"; do [[ -d $m ]] && existing+=("$m"); done
gen=${KEEL_BUILD:-$root/build}/gen
status=0

if out=$(/usr/bin/python3 tools/lint/check_includes.py --root "$root" 2>&1); then
  echo "ok - include rules: ${out#check_includes: }"
else
  echo "$out" | sed 's/^/# /'
  echo "not ok - include rules: $(echo "$out" | tail -1 | sed 's/^check_includes: //')"
  status=1
fi
[[ ${KEEL_LINT_CHECKS:-all} == includes ]] && exit $status

out=$(cppcheck --quiet --std=c++20 --language=c++ --enable=warning,performance,portability \
  --inline-suppr --error-exitcode=1 -I. -I"$gen" --suppress=missingIncludeSystem \
  "${existing[@]}" 2>&1)
if [[ $? -eq 0 ]]; then echo "ok - cppcheck: ${existing[*]}"; else echo "$out"; echo "not ok - cppcheck"; status=1; fi

if [[ -n ${KEEL_LINT_FILES:-} ]]; then
  read -r -a files <<<"$KEEL_LINT_FILES"
else
  mapfile -t files < <(find "${existing[@]}" -name '*.cpp' | sort)
fi
flags=(-std=c++20 -I. -I"$gen" -isystem /usr/include/eigen3 -DCPPUTEST_MEM_LEAK_DETECTION_DISABLED)
# A file passes once per content: the cache key hashes the file, the project headers it
# includes (from the compiler's .d file, when built) and .clang-tidy.
cache=${KEEL_BUILD:-$root/build}/lint-cache
mkdir -p "$cache"
key_of() {
  local f=$1 d=${KEEL_BUILD:-$root/build}/obj/$1.d deps=()
  [[ -f $d ]] && mapfile -t deps < <(tr -s ' \\' '\n' <"$d" | grep -E '^(io|kernel|hal|dynamics|net|panels_can|config|app)/' | sort -u)
  cat "$f" "${deps[@]}" .clang-tidy 2>/dev/null | sha1sum | cut -d' ' -f1
}
todo=()
for f in "${files[@]}"; do
  [[ -f $cache/$(key_of "$f") ]] || todo+=("$f")
done
log=$(mktemp)
# Each file's pass is cached as soon as it passes (an interrupted run keeps what it did).
export KEEL_LINT_LOG=$log KEEL_LINT_CACHE=$cache KEEL_LINT_FLAGS="${flags[*]}"
for f in "${todo[@]}"; do printf '%s\n%s\n' "$f" "$(key_of "$f")"; done | xargs -r -d '\n' -n 2 -P "$(nproc)" sh -c \
  'if clang-tidy --quiet "$0" -- $KEEL_LINT_FLAGS >"$KEEL_LINT_LOG.$(echo "$0" | tr / _)" 2>&1; then
     touch "$KEEL_LINT_CACHE/$1"; else echo "$0" >>"$KEEL_LINT_LOG.failed"; fi'
if [[ -s $log.failed ]]; then
  for f in "$log".*; do [[ $f == "$log.failed" ]] || grep -E "(error|warning):" -A3 "$f"; done | head -80
  echo "not ok - clang-tidy: $(tr '\n' ' ' <"$log.failed")"
  status=1
else
  echo "ok - clang-tidy: ${#files[@]} files (${#todo[@]} checked, the rest unchanged since they passed)"
fi
rm -f "$log" "$log".*
exit $status
