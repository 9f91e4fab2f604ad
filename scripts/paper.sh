#!/usr/bin/env bash
# Installs what is missing, builds what the main job needs (library, application, CLI: no tests,
# benchmarks or Python module) and reproduces the paper's Figures 2 and 3 into out/paper.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/stage.sh
bash scripts/setup.sh
stage "build (Release: library and CLI)" bash scripts/build.sh -DKINERR_BUILD_TESTS=OFF \
  -DKINERR_BUILD_BENCHMARKS=OFF -DKINERR_BUILD_PYTHON=OFF
stage "kinerr paper" ./build/cli/kinerr paper --out out/paper
