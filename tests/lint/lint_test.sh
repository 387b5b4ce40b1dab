#!/usr/bin/env bash
# Static analysis is part of the tests: the include rules (docs/layering.md), cppcheck and
# clang-tidy must be clean.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 3  # tools/lint.sh: one line each for the include rules, cppcheck and clang-tidy
tap_run "${KEEL_ROOT:?}/tools/lint.sh"
