#!/usr/bin/env bash
# kinerr run's cross-check (docs/conventions.md §23, README "Exit codes"): a Fourier answer that
# Monte Carlo contradicts is an error finding, and under fourier.unresolved: error the run exits
# 3 (not 2, bad input) after writing its outputs. The disagreement is real: issue 12's 3R arm
# with only an orientation grid, so the resolution assessment (which probes the position
# spectrum for position grids) has nothing to refuse, and queries answered on the paper's p-grid
# (p_max 60, where this arm needs ~400): P(|x - x0| < r_0.5) is 0.5 by construction against a
# Monte Carlo 0.478 (|z| ~ 19 at 2e5 samples, limit 3.99). The same arm under fourier.tolerance
# agrees and exits 0.
source "$(dirname "$0")/harness.sh" "$1"

arm() {  # $1: the fourier section
  cat <<YAML
name: arm3
units: {length: m, angle: deg}
threads: 2
chain:
  base: {x: 0.1, y: -0.2, theta: 15}
  links:
    - {length: 0.5, nominal_angle: 40, joint_error: {family: von_mises, stddev: 6}}
    - {length: 0.4, nominal_angle: -60, joint_error: {family: wrapped_normal, stddev: 5}}
    - {length: 0.3, nominal_angle: 80, joint_error: {family: wrapped_normal, stddev: 4}}
methods:
  fourier: true
  monte_carlo: {samples: 200000, seed: 12}
grids:
  orientation: {count: 36}
queries: {eps: [0.05, 0.1], delta: [5], radii: [0.5, 0.9], hdr: [0.5, 0.9], hdr_grid: 101}
outputs: {npy: false, png: false, report: true}
fourier: $1
YAML
}

# Under-resolved, strict: exit 3, the finding names the quantity and both values, report kept.
arm "{band_limit: 40, unresolved: error}" > "$work/strict.yaml"
"$kinerr" run "$work/strict.yaml" --out "$work/strict" > "$work/strict.out" 2> "$work/strict.err"
code=$?
[ "$code" = 3 ] || fail "under-resolved, unresolved: error: exit $code, expected 3 ($(cat "$work/strict.err"))"
grep -q "error: queries: Fourier disagrees with monte_carlo: P(|x - x0| < r_0.5" "$work/strict.err" ||
  fail "no error finding naming P(|x - x0| < r_0.5): $(cat "$work/strict.err")"
grep -q "fourier.unresolved: error" "$work/strict.err" || fail "exit 3 without saying why"
grep -q "DISAGREE" "$work/strict.out" || fail "summary does not say DISAGREE"
[ -s "$work/strict/arm3-report.json" ] || fail "exit 3 left no report"
/usr/bin/python3 - "$work/strict/arm3-report.json" <<'PY' || fail "report does not record the disagreement"
import json, sys
text = json.dumps(json.load(open(sys.argv[1])))
assert "cross_check" in text and "P(|x - x0| < r_0.5" in text, text[:400]
PY

# The same run without unresolved: error: the error finding, exit 0.
arm "{band_limit: 40}" > "$work/lenient.yaml"
"$kinerr" run "$work/lenient.yaml" --out "$work/lenient" > "$work/lenient.out" 2> "$work/lenient.err"
code=$?
[ "$code" = 0 ] || fail "under-resolved, lenient: exit $code, expected 0"
grep -q "error: queries: Fourier disagrees" "$work/lenient.err" || fail "lenient run: no error finding"

# Resolved by error control, strict: agrees, exit 0 (the disagreement above is the resolution's).
arm "{tolerance: 1.0e-3, unresolved: error}" > "$work/resolved.yaml"
"$kinerr" run "$work/resolved.yaml" --out "$work/resolved" > "$work/resolved.out" 2> "$work/resolved.err"
code=$?
[ "$code" = 0 ] || fail "resolved, unresolved: error: exit $code ($(cat "$work/resolved.err"))"
grep -q "DISAGREE" "$work/resolved.out" && fail "resolved run disagrees: $(cat "$work/resolved.out")"

finish cross_check
