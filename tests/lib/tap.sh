# TAP helpers for tests/*/*_test.sh, sourced. Every script follows this shape:
#
#   . "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
#   plan 12                      # first: how many checks this script prints (TAP "1..12")
#   at_exit 'rm -rf "$tmp"'      # clean-up; tap.sh owns the EXIT trap (never `trap ... EXIT`)
#   check "what" cmd...          # ok when cmd succeeds
#   ok "what" / nok "what"       # one line each
#   skip "why"                   # an explicit skip: "ok - # SKIP why", counted as skipped
#   tap_run cmd...               # cmd prints TAP lines itself (a python block): echoed, counted
#   bail "what is missing"       # a prerequisite is missing: one "not ok", exit 1
#   skip_rest "why"              # the remaining planned checks cannot run here: each one
#                                # skipped ("ok - # SKIP why"), exit 0
#   skip_all "why"               # nothing can run here: "1..0 # SKIP why", exit 0
#
# A script whose checks run inside another (tools/vm/run.sh) plans its own count; with
# KEEL_TAP_NESTED=1 its plan line becomes a comment, and the outer script plans the total.
# At exit tap.sh checks the plan: a script that printed fewer or more checks than it
# planned, printed none without a plan, or had any "not ok" exits non-zero, and says why
# on a "# ..." line. tools/test/run_all.sh counts the lines itself too (a planned check that
# never printed is a failure; "# SKIP" lines are skipped, not passed), so the tally holds
# even for a script that forgets this file.
fails=0
tap_planned=
tap_ran=0
tap_skipped=0
tap_exit_cmds=()

plan() {  # plan N: the number of check lines this script prints
  if [[ -n $tap_planned ]]; then
    echo "# plan: planned twice ($tap_planned, then $1)"
    fails=$((fails + 1))
    return
  fi
  tap_planned=$1
  if [[ -n ${KEEL_TAP_NESTED:-} ]]; then
    echo "# 1..$1 (nested: the caller's plan counts these)"  # e.g. inside the VM
  else
    echo "1..$1"
  fi
}
ok() {
  tap_ran=$((tap_ran + 1))
  echo "ok - $*"
}
nok() {
  tap_ran=$((tap_ran + 1))
  fails=$((fails + 1))
  echo "not ok - $*"
}
not_ok() { nok "$@"; }
check() {  # check "what" cmd...: ok when cmd succeeds
  local what=$1
  shift
  if "$@"; then ok "$what"; else nok "$what"; fi
}
skip() {  # skip "why": a check that cannot run here, said so
  tap_ran=$((tap_ran + 1))
  tap_skipped=$((tap_skipped + 1))
  echo "ok - # SKIP $*"
}
bail() {  # bail "what": a prerequisite is missing and no skip was declared: a failure
  nok "prerequisite missing: $*"
  exit 1
}
skip_rest() {  # skip_rest "why": skip every planned check not yet run, then exit
  while ((tap_ran < ${tap_planned:-0})); do skip "$*"; done
  exit 0
}
skip_all() {  # skip_all "why": the whole script cannot run here (before plan)
  tap_planned=0
  echo "1..0 # SKIP $*"
  exit 0
}
tap_run() {  # tap_run cmd...: cmd prints its own "ok"/"not ok" lines; they are counted
  local out rc line
  out=$("$@")
  rc=$?
  while IFS= read -r line; do
    case $line in
      "not ok"*) tap_ran=$((tap_ran + 1)); fails=$((fails + 1)) ;;
      "ok"*"# SKIP"*) tap_ran=$((tap_ran + 1)); tap_skipped=$((tap_skipped + 1)) ;;
      "ok"*) tap_ran=$((tap_ran + 1)) ;;
    esac
    printf '%s\n' "$line"
  done <<<"$out"
  if ((rc != 0)); then
    echo "# tap_run: $1 exited $rc"
    fails=$((fails + 1))
  fi
  return "$rc"
}
at_exit() {  # at_exit 'command': run at exit (last registered first), before the plan check
  tap_exit_cmds=("$1" "${tap_exit_cmds[@]}")
}
tap_end() {
  local rc=$? c
  trap - EXIT
  for c in "${tap_exit_cmds[@]}"; do eval "$c"; done
  if [[ -z $tap_planned ]]; then
    echo "# plan: none (call \"plan N\" before the first check)"
  elif ((tap_ran != tap_planned)); then
    echo "# plan: $tap_planned planned, $tap_ran ran"
    rc=1
  fi
  if ((fails > 0)); then
    echo "# $fails of $tap_ran checks failed"
    rc=1
  fi
  exit "$rc"
}
trap tap_end EXIT
