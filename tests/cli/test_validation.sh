#!/usr/bin/env bash
# The CLI rules of docs/validation.md (V-cli-*), one check each: exit code 2, one line on stderr
# that names the field (or the argument) and the rule, nothing on stdout, no output file.
# tests/test_validation.cpp checks that every V-cli ID documented is checked here.
source "$(dirname "$0")/harness.sh" "$1"

cat > "$work/good.yaml" <<'YAML'
name: tiny
units: {length: m, angle: deg}
chain: {links: [{length: 1, joint_error: {family: wrapped_normal, stddev: 5}}]}
fourier: {band_limit: 4}
grids: {orientation: {count: 8}}
outputs: {png: false}
YAML

# expect_refusal ID FIELD RULE -- ARGS...: runs kinerr ARGS and checks the refusal.
expect_refusal() {
  local id="$1" field="$2" rule="$3"
  shift 4
  "$kinerr" "$@" > "$work/$id.out" 2> "$work/$id.err"
  local code=$?
  [ "$code" = 2 ] || fail "$id: exit code $code, expected 2 ($(cat "$work/$id.err"))"
  [ "$(wc -l < "$work/$id.err")" = 1 ] || fail "$id: stderr is not one line: $(cat "$work/$id.err")"
  grep -qF -- "$field" "$work/$id.err" || fail "$id: message does not name '$field': $(cat "$work/$id.err")"
  grep -qF -- "$rule" "$work/$id.err" || fail "$id: message does not state '$rule': $(cat "$work/$id.err")"
  [ ! -s "$work/$id.out" ] || fail "$id: printed on stdout: $(cat "$work/$id.out")"
}

expect_refusal V-cli-missing-config "config" "is required" -- run
expect_refusal V-cli-nonexistent-config "$work/none.yaml" "cannot read the file" -- run "$work/none.yaml" --out "$work/o1"
mkdir -p "$work/a-directory.yaml"
expect_refusal V-cli-config-directory "a-directory.yaml" "is a directory, not a file" -- run "$work/a-directory.yaml" --out "$work/o2"
expect_refusal V-cli-empty-config-path "config" "the path is empty" -- run "" --out "$work/o3"
expect_refusal V-cli-unknown-flag "--frobnicate" "not expected" -- run "$work/good.yaml" --frobnicate
expect_refusal V-cli-unknown-subcommand "frobnicate" "unknown command" -- frobnicate
expect_refusal V-cli-no-subcommand "subcommand" "required" --
expect_refusal V-cli-extra-argument "second.yaml" "not expected" -- run "$work/good.yaml" "$work/second.yaml"
expect_refusal V-cli-out-missing-value "--out" "required" -- run "$work/good.yaml" --out
touch "$work/a-file"
expect_refusal V-cli-out-file "--out" "exists and is not a directory" -- run "$work/good.yaml" --out "$work/a-file"
expect_refusal V-cli-out-unwritable "--out" "cannot create the directory" -- run "$work/good.yaml" --out "$work/a-file/sub"
expect_refusal V-cli-out-unwritable "--out" "cannot create the directory" -- paper --out "$work/a-file/sub"
# A bad configuration: the file, the field (with its line) and the rule on one line.
printf 'units: {length: m, angle: deg}\nchain: {links: [{length: -1}]}\ngrids: {orientation: {count: 8}}\n' > "$work/bad.yaml"
expect_refusal V-cli-bad-config "bad.yaml: chain.links[0].length (line 2)" "must be >= 0" -- run "$work/bad.yaml" --out "$work/o4"
[ ! -e "$work/o4" ] || fail "V-cli-bad-config: created --out for a configuration it refused"
# A key holding a line break is quoted on the same line.
printf 'units: {length: m, angle: deg}\n"a\\nb": 1\nchain: {links: [{length: 1}]}\ngrids: {orientation: {count: 8}}\n' > "$work/newline.yaml"
expect_refusal V-cli-one-line 'a\nb' "unknown key" -- run "$work/newline.yaml" --out "$work/o5"

# kinerr allocate (docs/config.md, "allocate"): each rule of the allocate section.
allocate_fourier='fourier: {band_limit: 20, p_grid: {rule: gauss_legendre, p_max: 20, panels: 20, order: 10}}'
allocate_case() {  # ID FIELD RULE SECTION-TEXT [EXTRA-TOP-LEVEL] [FOURIER]
  local id="$1" field="$2" rule="$3" section="$4" extra="${5:-}"
  local fourier="${6:-$allocate_fourier}"
  printf 'name: al\nunits: {length: m, angle: deg}\nchain:\n  links:\n    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 10}}\n    - {length: 1.0, nominal_angle: 90, joint_error: {family: wrapped_normal, stddev: 10}}\n    - {length: 1.0, nominal_angle: 90}\n%s\nmethods: {fourier: true}\n%s\n%s\n' "$fourier" "$extra" "$section" > "$work/$id.yaml"
  expect_refusal "$id" "$field" "$rule" -- allocate "$work/$id.yaml" --out "$work/$id-out"
  [ ! -e "$work/$id-out" ] || fail "$id: created --out for a configuration it refused"
}
ok_vars='  variables: [{joint: 1, bounds: [1, 20]}]'
allocate_case V-allocate-missing "allocate" "missing" ""
allocate_case V-allocate-queries "queries" "not used" "allocate: {requirement: {eps: 0.5, probability: 0.9}, variables: [{joint: 1, bounds: [1, 20]}]}" "queries: {eps: [0.5]}"
allocate_case V-allocate-unknown-key "allocate.budget" "unknown key" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  budget: 3
$ok_vars"
allocate_case V-allocate-requirement "allocate.requirement" "needs eps and probability" "allocate:
  requirement: {eps: 0.5}
$ok_vars"
allocate_case V-allocate-eps "allocate.requirement.eps" "must be > 0" "allocate:
  requirement: {eps: -0.5, probability: 0.9}
$ok_vars"
allocate_case V-allocate-probability "allocate.requirement.probability" "must lie in (0, 1)" "allocate:
  requirement: {eps: 0.5, probability: 1.5}
$ok_vars"
allocate_case V-allocate-delta "allocate.requirement.delta" "must lie in (0, 180 deg)" "allocate:
  requirement: {eps: 0.5, probability: 0.9, delta: 200}
$ok_vars"
allocate_case V-allocate-margin "allocate.margin" "probability + margin < 1" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  margin: 0.2
$ok_vars"
allocate_case V-allocate-variable-target "allocate.variables[0]" "exactly one of joint, link" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, link: 1, bounds: [1, 20]}]"
allocate_case V-allocate-variable-index "allocate.variables[0].joint" "must be an integer in [1, 3]" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 7, bounds: [1, 20]}]"
allocate_case V-allocate-variable-family "allocate.variables[0]" "cannot vary" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 3, bounds: [1, 20]}]"
allocate_case V-allocate-bounds "allocate.variables[0].bounds" "need 0 < lower < upper" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, bounds: [20, 1]}]"
allocate_case V-allocate-cost "allocate.variables[0].cost.exponent" "must lie in (0, 8]" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, bounds: [1, 20], cost: {exponent: 0}}]"
allocate_case V-allocate-grades "allocate.variables[0].grades[1]" "spread must be > 0 and price >= 0" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, grades: [[2, 10], [-1, 5]]}]"
allocate_case V-allocate-mixed "allocate.variables" "either every variable has grades or none" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, grades: [[2, 10], [4, 5]]}, {joint: 2, bounds: [1, 20]}]"
allocate_case V-allocate-duplicate "allocate.variables[1]" "joint_1 appears twice" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
  variables: [{joint: 1, bounds: [1, 20]}, {joint: 1, bounds: [2, 20]}]"
allocate_case V-allocate-certificate "allocate.certificate.samples" "must be an integer in [1000, 10^9]" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
$ok_vars
  certificate: {samples: 10}"
allocate_case V-allocate-frame "fourier.frame" "base frame only" "allocate:
  requirement: {eps: 0.5, probability: 0.9}
$ok_vars" "" "fourier: {band_limit: 20, frame: tool, p_grid: {rule: gauss_legendre, p_max: 20, panels: 20, order: 10}}"
allocate_case V-allocate-infeasible "allocate.variables" "no allocation within the bounds meets the requirement" "allocate:
  requirement: {eps: 0.01, probability: 0.99}
  variables: [{joint: 1, bounds: [10, 20]}]"

# The valid configuration still runs (the checks above are not refusing everything).
"$kinerr" run "$work/good.yaml" --out "$work/good-out" > /dev/null 2> "$work/good.err" || fail "good config: $(cat "$work/good.err")"
[ -s "$work/good-out/tiny-report.json" ] || fail "good config wrote no report"
[ ! -e "$work/good-out/.kinerr-write-test" ] || fail "the --out write test left its probe behind"
"$kinerr" --help > /dev/null 2>&1 || fail "--help exits non-zero"

finish "cli validation"
