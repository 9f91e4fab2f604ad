#!/usr/bin/env bash
# Installs what is missing, builds kinerr (Release, build/) and runs its whole test suite. The
# deeper checks (the suite under AddressSanitizer + UndefinedBehaviorSanitizer, bounded fuzzing)
# are scripts/test_sanitizers.sh and scripts/fuzz.sh, which CI (.ci/run) runs after this.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/stage.sh
bash scripts/setup.sh
# The suite needs the tests and the Python module, not the benchmarks (build them with
# `bash scripts/build.sh -DKINERR_BUILD_BENCHMARKS=ON`).
stage "build (Release)" bash scripts/build.sh -DKINERR_BUILD_TESTS=ON -DKINERR_BUILD_PYTHON=ON \
  -DKINERR_BUILD_BENCHMARKS=OFF
stage "test suite (Release)" ctest --test-dir build --output-on-failure -j "$(nproc)"
