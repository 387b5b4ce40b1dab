#!/usr/bin/env bash
# Static analysis is part of the tests: cppcheck and clang-tidy must be clean.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/tap.sh"
plan 2  # tools/lint.sh: one line for cppcheck, one for clang-tidy
tap_run "${KEEL_ROOT:?}/tools/lint.sh"
