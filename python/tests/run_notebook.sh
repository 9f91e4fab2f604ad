#!/bin/bash
# Executes a notebook with `jupyter nbconvert --to notebook --execute` (Debian jupyter-nbconvert
# and python3-ipykernel) into OUT_DIR. Exits 77 (ctest: skipped) with the reason when nbconvert
# or the kernel is missing.
# Usage: run_notebook.sh NOTEBOOK OUT_DIR
set -euo pipefail
notebook=$1 out=$2
if ! command -v jupyter-nbconvert >/dev/null 2>&1; then
  echo "SKIP: jupyter-nbconvert is not installed (Debian: jupyter-nbconvert)"; exit 77
fi
if ! /usr/bin/python3 -c "import ipykernel" 2>/dev/null; then
  echo "SKIP: the python3 kernel is not installed (Debian: python3-ipykernel)"; exit 77
fi
mkdir -p "$out"
cd "$out"
jupyter-nbconvert --to notebook --execute --ExecutePreprocessor.timeout=120 \
  --ExecutePreprocessor.kernel_name=python3 --output-dir "$out" --output executed.ipynb "$notebook"
echo "executed $notebook"
