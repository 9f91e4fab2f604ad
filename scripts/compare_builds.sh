#!/usr/bin/env bash
# Runs every example configuration (examples/*.yaml) and `kinerr paper` with two kinerr CLIs and
# checks that their outputs agree bit for bit: every .npy file byte for byte, every JSON sidecar
# and NAME-report.json value for value except wall times ("seconds", "time", "timings" keys and
# the run's own estimate of them). What a refactoring must leave unchanged.
# Usage: compare_builds.sh OLD_KINERR NEW_KINERR [EXAMPLE.yaml ...]; needs /usr/bin/python3.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
configs=("$@")
[ ${#configs[@]} -gt 0 ] || configs=(examples/*.yaml)
status=0
run_both() {  # NAME ARGS...: runs both CLIs with ARGS and --out DIR/{old,new}/NAME
  local name=$1
  shift
  for side in old new; do
    local bin=$old
    [ $side = new ] && bin=$new
    "$bin" "$@" --out "$work/$side/$name" >"$work/$side-$name.stdout" 2>"$work/$side-$name.stderr" ||
      { echo "FAIL: $side build exited $? on $name"; cat "$work/$side-$name.stderr"; status=1; }
  done
}
for config in "${configs[@]}"; do run_both "$(basename "$config" .yaml)" run "$config"; done
run_both paper paper
/usr/bin/python3 - "$work/old" "$work/new" <<'PY' || status=1
import json, sys
from pathlib import Path

old, new = Path(sys.argv[1]), Path(sys.argv[2])
TIME_KEYS = {"seconds", "time", "times", "timings", "wall_seconds", "elapsed", "estimate_seconds"}

def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in TIME_KEYS and "seconds" not in k}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value

problems, compared = [], 0
old_files = {p.relative_to(old) for p in old.rglob("*") if p.is_file()}
new_files = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
for missing in sorted(old_files ^ new_files):
    problems.append(f"only in {'old' if missing in old_files else 'new'}: {missing}")
for rel in sorted(old_files & new_files):
    a, b = old / rel, new / rel
    if rel.suffix == ".npy":
        compared += 1
        if a.read_bytes() != b.read_bytes():
            problems.append(f"differs: {rel}")
    elif rel.suffix == ".json":
        compared += 1
        if strip(json.loads(a.read_text())) != strip(json.loads(b.read_text())):
            problems.append(f"differs (values other than times): {rel}")
for p in problems:
    print("FAIL:", p)
print(f"compare_builds: {compared} files compared, {len(problems)} difference(s)")
sys.exit(1 if problems else 0)
PY
exit $status
