#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with AddressSanitizer and UndefinedBehaviorSanitizer)
# in build-fuzz/, replays the committed reproducers of past findings (tests/data/fuzz_regressions/)
# and fuzzes each loader for a bounded time on a copy of its committed corpus (fuzz/corpus/; the
# repository is not modified). Fails on any crash, sanitizer report, leak, timeout or
# out-of-memory, leaving the reproducer in the scratch directory it prints.
# Usage: fuzz.sh [SECONDS_PER_TARGET]   (default 25: both targets within the 60 s budget)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-25}
dir=${KINERR_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${KINERR_JOBS:-$(nproc)}
targets=(fuzz_config fuzz_samples)
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 is missing (bash scripts/setup.sh)"; exit 1; }
CC=clang-14 CXX=clang++-14 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DKINERR_SANITIZE="fuzzer-no-link;address;undefined" -DKINERR_BUILD_FUZZERS=ON \
  -DKINERR_BUILD_TESTS=OFF -DKINERR_BUILD_CLI=OFF -DKINERR_BUILD_PYTHON=OFF \
  -DKINERR_BUILD_BENCHMARKS=OFF -DKINERR_INSTALL=OFF -DKINERR_ENABLE_OPENMP=OFF >/dev/null
cmake --build "$dir" -j "$jobs" --target "${targets[@]}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
work=$(mktemp -d "${TMPDIR:-/tmp}/kinerr-fuzz.XXXXXX")
# Per input: 10 s and 2 GiB at most (a loader only parses and validates); -max_len above the
# largest corpus file.
limits=(-timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1)
status=0
total=0
for target in "${targets[@]}"; do
  kind=${target#fuzz_}
  exe="$dir/fuzz/$target"
  dict=()
  [ -f "fuzz/$kind.dict" ] && dict=(-dict="fuzz/$kind.dict")
  regressions="tests/data/fuzz_regressions/$kind"
  if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
    if ! "$exe" "${limits[@]}" "$regressions"/* >"$work/$target-regressions.log" 2>&1; then
      echo "FAIL: $target on a committed reproducer ($regressions):"
      tail -n 40 "$work/$target-regressions.log"
      status=1
      continue
    fi
  fi
  mkdir -p "$work/$target-corpus" "$work/$target-artifacts"
  cp "fuzz/corpus/$kind"/* "$work/$target-corpus/"
  if "$exe" "${limits[@]}" "${dict[@]}" -max_total_time="$seconds" \
       -artifact_prefix="$work/$target-artifacts/" "$work/$target-corpus" >"$work/$target.log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$target.log" | tail -n 1)
    echo "$target: ${runs:-?} executions in ${seconds} s, no finding"
    total=$((total + ${runs:-0}))
  else
    echo "FAIL: $target found a crash, sanitizer report, leak, timeout or out-of-memory:"
    tail -n 60 "$work/$target.log"
    echo "reproducer(s): $(ls "$work/$target-artifacts"/* 2>/dev/null | tr '\n' ' ')"
    status=1
  fi
done
echo "fuzzing: $total executions in all"
if [ "$status" = 0 ]; then rm -rf "$work"; else echo "logs and reproducers kept in $work"; fi
exit "$status"
