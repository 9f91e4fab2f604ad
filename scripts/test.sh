#!/usr/bin/env bash
# Installs what is missing, builds kinerr and runs the whole test suite (Release, build/), then
# the suite again under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/) and the
# loaders' fuzz targets for a bounded time (build-fuzz/). Fails if any stage fails.
set -euo pipefail
cd "$(dirname "$0")/.."
stage() {
  local name=$1 start=$SECONDS
  shift
  echo "== $name"
  "$@"
  echo "== $name: passed in $((SECONDS - start)) s"
}
bash scripts/setup.sh
stage "build (Release)" bash scripts/build.sh
stage "test suite (Release)" ctest --test-dir build --output-on-failure -j "$(nproc)"
stage "test suite under ASan + UBSan" bash scripts/test_sanitizers.sh
stage "fuzzing (bounded)" bash scripts/fuzz.sh
