#!/usr/bin/env bash
# A run's outputs appear whole or not at all (app/output_set.hpp). `kinerr run` is killed with
# SIGKILL at random points while it reruns into a directory that holds a finished set: after every
# kill, `kinerr verify` must say either "complete" (every listed file with its size and SHA-256)
# or "unfinished", never pass a mix. A final rerun publishes a whole set and leaves no temporary
# of the killed runs. Then a run into a full file system (a 256 KiB tmpfs) must exit 1 with one
# error line, publish no manifest and leave no temporary; skipped, with the reason, where
# `mount -t tmpfs` is not permitted.
source "$(dirname "$0")/harness.sh" "$1"
trap 'umount "$work/small" 2> /dev/null; rm -rf "$work"' EXIT

cat > "$work/arm.yaml" <<'YAML'
name: killed
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 10}}
  repeat: 3
fourier:
  band_limit: 12
  p_grid: {rule: trapezoid, step: 0.2, count: 300}
methods:
  fourier: true
  monte_carlo: {samples: 400000, seed: 3}
grids:
  cartesian: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 120}
  polar: {r_max: 3.5, r_count: 100, phi_count: 120}
  orientation: {count: 90}
YAML
out="$work/out"
expected="killed-fourier-cartesian.npy killed-fourier-cartesian.json killed-fourier-polar.npy
killed-fourier-polar.json killed-fourier-orientation.npy killed-fourier-orientation.json
killed-monte_carlo-cartesian.npy killed-monte_carlo-cartesian.json killed-monte_carlo-polar.npy
killed-monte_carlo-polar.json killed-monte_carlo-orientation.npy killed-monte_carlo-orientation.json
killed-position.png killed-orientation.png killed-report.json"

start=$(date +%s%N)
"$kinerr" run "$work/arm.yaml" --out "$out" --progress never > "$work/first.log" 2>&1 ||
  fail "first run exited non-zero: $(cat "$work/first.log")"
duration_ms=$((($(date +%s%N) - start) / 1000000))
"$kinerr" verify "$out" --name killed > "$work/verify.log" ||
  fail "a finished run is not complete: $(cat "$work/verify.log")"
for f in $expected; do
  grep -q "\"name\": \"$f\"" "$out/killed-manifest.json" || fail "the manifest does not list $f"
done

# Seeded, so that a failure can be replayed. Odd kills: delays spread over the whole run. Even
# kills: once the previous manifest is gone (the run has begun to replace the set, which happens
# only after the computation, so a uniform delay may miss that window, as it did under ASan)
# plus a random few milliseconds, so that some kills surely land while the set is being written.
RANDOM=20261219
complete=0
unfinished=0
for i in $(seq 1 10); do
  delay_ms=$((RANDOM % (duration_ms + 1)))
  "$kinerr" run "$work/arm.yaml" --out "$out" --progress never > /dev/null 2>&1 &
  pid=$!
  if [ $((i % 2)) -eq 0 ]; then
    while [ -e "$out/killed-manifest.json" ] && kill -0 "$pid" 2> /dev/null; do :; done
    delay_ms=$((RANDOM % 20))
  fi
  sleep "$(awk -v ms="$delay_ms" 'BEGIN { printf "%.3f", ms / 1000 }')"
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  if "$kinerr" verify "$out" --name killed > "$work/verify.log"; then
    complete=$((complete + 1))
  else
    grep -q "killed: unfinished: " "$work/verify.log" ||
      fail "kill $i after $delay_ms ms: verify neither complete nor unfinished: $(cat "$work/verify.log")"
    unfinished=$((unfinished + 1))
  fi
done
echo "kills: $complete left a complete set, $unfinished an unfinished one (run takes $duration_ms ms)"
[ "$unfinished" -gt 0 ] || fail "no kill landed inside a run: the check tested nothing"

"$kinerr" run "$work/arm.yaml" --out "$out" --progress never > "$work/last.log" 2>&1 ||
  fail "rerun after kills exited non-zero: $(cat "$work/last.log")"
"$kinerr" verify "$out" > "$work/verify.log" || fail "rerun is not complete: $(cat "$work/verify.log")"
stray=$(find "$out" -name '.*.tmp.*')
[ -z "$stray" ] || fail "temporaries of killed runs are left: $stray"

# A torn manifest is an unfinished set, not an error of the reader.
head -c 40 "$out/killed-manifest.json" > "$work/torn" && cat "$work/torn" > "$out/killed-manifest.json"
if "$kinerr" verify "$out" > "$work/verify.log"; then fail "a torn manifest passed verify"; fi
grep -q "killed: unfinished: " "$work/verify.log" || fail "torn manifest: $(cat "$work/verify.log")"

mkdir -p "$work/small"
if mount -t tmpfs -o size=256k tmpfs "$work/small" 2> "$work/mount.log"; then
  if "$kinerr" run "$work/arm.yaml" --out "$work/small/out" --progress never \
       > /dev/null 2> "$work/full.err"; then
    fail "a run into a 256 KiB file system succeeded"
  else
    code=$?
    [ "$code" = 1 ] || fail "full disk: exit code $code, expected 1"
    # One write error line naming the cause (the run's own findings about its resolution and
    # its cross-check against Monte Carlo may precede it).
    [ "$(grep -c '^kinerr: error: .*No space left on device$' "$work/full.err")" = 1 ] ||
      fail "full disk: not one error line naming the cause: $(cat "$work/full.err")"
    [ ! -e "$work/small/out/killed-manifest.json" ] || fail "full disk: a manifest was published"
    [ -z "$(find "$work/small" -name '.*.tmp.*')" ] || fail "full disk: temporaries are left"
    if "$kinerr" verify "$work/small/out" --name killed > /dev/null; then
      fail "full disk: verify says complete"
    fi
  fi
  umount "$work/small"
else
  echo "SKIP full-filesystem case: mount -t tmpfs failed ($(head -1 "$work/mount.log"))"
fi
finish test_output_sets
