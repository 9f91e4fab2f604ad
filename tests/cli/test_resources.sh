#!/usr/bin/env bash
# Resource limits and progress bars (docs/resources.md): an oversized configuration is refused
# up front with exit 2, one line naming the field, the estimate and the limit, and no output
# written; limits come from the configuration or the command line; --progress always prints a bar
# on stderr for a Monte Carlo run and leaves stdout as it is without it.
source "$(dirname "$0")/harness.sh" "$1"

head_yaml() {
  cat <<'YAML'
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 10}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 10}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 10}}
YAML
}

# expect_refusal NAME NEEDLE... : exit 2, exactly one line on stderr holding every needle, nothing
# on stdout, no output directory contents.
expect_refusal() {
  local name="$1"
  shift
  local code
  "$kinerr" run "$work/$name.yaml" --out "$work/out-$name" "${EXTRA_ARGS[@]}" > "$work/stdout" 2> "$work/stderr"
  code=$?
  [ "$code" -eq 2 ] || fail "$name: exit code $code, expected 2 ($(cat "$work/stderr"))"
  [ "$(wc -l < "$work/stderr")" -eq 1 ] || fail "$name: stderr is not one line: $(cat "$work/stderr")"
  [ -s "$work/stdout" ] && fail "$name: wrote to stdout: $(cat "$work/stdout")"
  for needle in "$@"; do
    grep -qF -- "$needle" "$work/stderr" || fail "$name: message lacks '$needle': $(cat "$work/stderr")"
  done
  if [ -d "$work/out-$name" ] && [ -n "$(ls -A "$work/out-$name")" ]; then fail "$name: left output files"; fi
}

# R-grid-values: a full grid of 1.15e10 values.
{ head_yaml; cat <<'YAML'
name: huge-grid
grids:
  full: {x: [-3, 3], y: [-3, 3], count: 4000, theta_count: 720}
YAML
} > "$work/huge-grid.yaml"
EXTRA_ARGS=()
expect_refusal huge-grid "grids.full: 4000 x 4000 x 720" "2^28"

# R-memory: 400 x 400 x 180 values per array with a 0.5 GB limit in the configuration.
{ head_yaml; cat <<'YAML'
name: big-grid
grids:
  full: {x: [-3, 3], y: [-3, 3], count: 400, theta_count: 180}
limits: {max_memory_gb: 0.5}
YAML
} > "$work/big-grid.yaml"
expect_refusal big-grid "grids.full: 400 x 400 x 180 values" "more than the limit 500 MB" "limits.max_memory_gb"

# R-time: 5e11 Monte Carlo samples under the default one-hour limit.
{ head_yaml; cat <<'YAML'
name: long-mc
methods:
  fourier: false
  monte_carlo: {samples: 500000000000}
grids:
  orientation: {count: 36}
YAML
} > "$work/long-mc.yaml"
expect_refusal long-mc "methods.monte_carlo.samples: 5e+11 samples x 3 random factors take ~" \
  "more than the limit 1 h" "limits.max_seconds"

# R-limits-cli: the command line lowers a limit below a run the defaults accept ...
{ head_yaml; cat <<'YAML'
name: mc
methods:
  fourier: false
  monte_carlo: {samples: 4000000, seed: 5}
grids:
  cartesian: {x: [-3, 3], y: [-3, 3], count: 64}
outputs: {npy: false, png: false, report: false}
YAML
} > "$work/mc.yaml"
EXTRA_ARGS=(--max-seconds 0.001)
expect_refusal mc "methods.monte_carlo.samples: 4000000 samples" "--max-seconds"
# ... and raises one the configuration sets.
sed 's/^outputs:.*/outputs: {npy: false, png: false, report: false}\nlimits: {max_seconds: 0.001}/' "$work/mc.yaml" > "$work/mc-low.yaml"
EXTRA_ARGS=()
expect_refusal mc-low "methods.monte_carlo.samples"
"$kinerr" run "$work/mc-low.yaml" --out "$work/out-raised" --max-seconds 3600 --progress never > /dev/null 2> "$work/stderr" \
  || fail "--max-seconds did not raise the configuration's limit: $(cat "$work/stderr")"
"$kinerr" run "$work/mc.yaml" --out "$work/out" --max-memory-gb -1 > /dev/null 2> "$work/stderr"
[ $? -eq 2 ] || fail "--max-memory-gb -1 accepted"

# R-progress-mode: --progress always draws a bar for the Monte Carlo run on stderr (plain lines:
# stderr is a file here) reaching 100 %; stdout is the same as with --progress never.
"$kinerr" run "$work/mc.yaml" --out "$work/out-a" --progress always > "$work/stdout-always" 2> "$work/stderr-always" \
  || fail "--progress always failed: $(cat "$work/stderr-always")"
"$kinerr" run "$work/mc.yaml" --out "$work/out-a" --progress never > "$work/stdout-never" 2> "$work/stderr-never" \
  || fail "--progress never failed: $(cat "$work/stderr-never")"
grep -q 'monte_carlo .*\[#*\.*\] *0%' "$work/stderr-always" || fail "no 0 % bar: $(cat "$work/stderr-always")"
grep -q 'monte_carlo .*\[#\{30\}\] 100%.*done' "$work/stderr-always" || fail "no 100 % bar: $(cat "$work/stderr-always")"
[ "$(grep -c monte_carlo "$work/stderr-always")" -le 5 ] || fail "more than five progress lines on a non-terminal"
[ -s "$work/stderr-never" ] && fail "--progress never wrote to stderr: $(cat "$work/stderr-never")"
# The summary's time line differs from run to run; everything else must be equal.
diff <(grep -v ' time ' "$work/stdout-always") <(grep -v ' time ' "$work/stdout-never") > /dev/null \
  || fail "stdout differs with --progress always"
"$kinerr" run "$work/mc.yaml" --out "$work/out-a" --progress sometimes > /dev/null 2> "$work/stderr"
[ $? -eq 2 ] || fail "--progress sometimes accepted"
grep -qF -- "--progress: sometimes not in {auto,always,never}" "$work/stderr" || fail "--progress message: $(cat "$work/stderr")"

finish "cli resources"
