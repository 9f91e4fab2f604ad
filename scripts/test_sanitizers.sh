#!/usr/bin/env bash
# The test suite under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer, in
# build-asan/ (RelWithDebInfo: optimised, with line numbers in the reports). Any report fails the
# test that triggered it. The Python module and the install test are left out: the interpreter
# and a downstream consumer are not instrumented. Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${KINERR_ASAN_BUILD_DIR:-build-asan}
jobs=${KINERR_JOBS:-$(nproc)}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINERR_SANITIZE="address;undefined" \
  -DKINERR_BUILD_PYTHON=OFF -DKINERR_BUILD_BENCHMARKS=OFF -DKINERR_INSTALL=OFF \
  -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$dir" -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp:print_suppressions=0
# Label `asan_slow`: tests too slow under the sanitizers (none at present; see docs/robustness.md).
ctest --test-dir "$dir" --output-on-failure -j "$jobs" -LE asan_slow "$@"
