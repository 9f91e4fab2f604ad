# Sourced by the tests/cli/test_*.sh scripts (not a test itself: the suite globs test_*.sh).
# Arguments: the kinerr binary. Gives $kinerr, a scratch directory $work removed on exit,
# fail MESSAGE (counted) and finish NAME (the summary line and the exit status).
set -u
kinerr="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() {
  if [ "$failures" = 0 ]; then echo "$1: all checks passed"; exit 0; fi
  echo "$1: $failures failure(s)"
  exit 1
}
