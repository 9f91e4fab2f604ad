#!/usr/bin/env bash
# Installs what is missing, builds kinerr and reproduces the paper's Figures 2 and 3 into out/paper.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/cli/kinerr paper --out out/paper
