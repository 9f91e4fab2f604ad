#!/usr/bin/env bash
# kinerr allocate (docs/allocation.md): the examples/allocate-*.yaml run and exit 0; their output
# sets are whole; the report's certificate is recomputed from its own numbers (Monte Carlo
# P >= p - 3 SE at every binding pose) and holds; kinerr's allocation meets the design target at
# every pose; no stack-up allocation that meets the design target is cheaper than kinerr's (the
# optimiser's tolerance: 1e-3 of the cost); the CSV's totals are the sums of its rows. An
# under-resolved configuration whose certificate fails exits 3 and still writes its report.
source "$(dirname "$0")/harness.sh" "$1"
src="$2"

for example in "$src"/examples/allocate-*.yaml; do
  name=$(basename "$example" .yaml)
  if ! "$kinerr" allocate "$example" --out "$work/$name" > "$work/stdout" 2> "$work/stderr"; then
    fail "$name: $(cat "$work/stderr")"
    continue
  fi
  "$kinerr" verify "$work/$name" --name "$name" > /dev/null || fail "$name: output set not whole"
  /usr/bin/python3 - "$work/$name/$name-allocation" <<'PY' || fail "$name: report checks"
import csv, json, sys
stem = sys.argv[1]
r = json.load(open(stem + ".json"))
p = r["requirement"]["probability"]
cert = r["certificate"]
assert cert["poses"], "no binding pose certified"
for c in cert["poses"]:
    assert c["monte_carlo"] >= p - 3 * c["standard_error"], c
    assert c["holds"], c
assert cert["holds"]
best = r["allocation"]
assert best["min_probability"] >= r["design_target"] - 1e-12, best
assert [b["pose"] for b in r["binding_poses"]][0] == best["worst_pose"]
for s in r["stack_ups"]:
    if s["found"] and s["min_probability"] >= r["design_target"]:
        assert best["cost"] <= s["cost"] * (1 + 1e-3), (best["cost"], s)
rows = list(csv.DictReader(open(stem + ".csv")))
for method in {row["method"] for row in rows}:
    parts = [float(x["cost"]) for x in rows if x["method"] == method and x["variable"] != "total"]
    total = [float(x["cost"]) for x in rows if x["method"] == method and x["variable"] == "total"]
    assert abs(sum(parts) - total[0]) <= 1e-12 * total[0], (method, parts, total)
PY
done

# Poses from a CSV next to the configuration (sweep.csv is relative to the file's directory):
# the report names both poses and the binding pose's angles come from the file.
mkdir -p "$work/csvcase"
printf '20,70\n20,100\n' > "$work/csvcase/poses.csv"
cat > "$work/csvcase/c.yaml" <<'YAML'
name: csv
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 15}}
    - {length: 0.7, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 15}}
fourier:
  band_limit: 36
  p_grid: {rule: gauss_legendre, p_max: 25, panels: 25, order: 10}
methods: {fourier: true}
sweep: {csv: poses.csv}
allocate:
  requirement: {eps: 1.0, probability: 0.95}
  variables: [{joint: 1, bounds: [15, 60]}, {joint: 2, bounds: [15, 60]}]
  certificate: {samples: 20000, seed: 3}
YAML
kinerr_abs=$(cd "$(dirname "$kinerr")" && pwd)/$(basename "$kinerr")
(cd "$work" && "$kinerr_abs" allocate csvcase/c.yaml --out "$work/csv-out" > /dev/null 2> "$work/csv.err") ||
  fail "sweep.csv: $(cat "$work/csv.err")"
/usr/bin/python3 - "$work/csv-out/csv-allocation.json" <<'PY' || fail "sweep.csv: report"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["poses"] == 2 and r["pose_source"] == "csv", r["poses"]
assert r["binding_poses"][0]["joints"][0] == 20, r["binding_poses"]
PY

# Under-resolved on purpose (p_max 3.5 cuts the disc integral where it overshoots): the
# Fourier answer is optimistic, the certificate fails, the run exits 3 and keeps its report.
cat > "$work/bad.yaml" <<'YAML'
name: bad
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 10}}
    - {length: 1.0, nominal_angle: 90, joint_error: {family: wrapped_normal, stddev: 10}}
fourier:
  band_limit: 20
  p_grid: {rule: gauss_legendre, p_max: 3.5, panels: 4, order: 10}
methods:
  fourier: true
allocate:
  requirement: {eps: 1.0, probability: 0.9}
  variables:
    - {joint: 1, bounds: [1, 40]}
    - {joint: 2, bounds: [1, 40]}
  certificate: {samples: 20000, seed: 1}
YAML
"$kinerr" allocate "$work/bad.yaml" --out "$work/bad" > "$work/bad.out" 2> "$work/bad.err"
code=$?
[ "$code" = 3 ] || fail "failing certificate: exit $code, expected 3 ($(cat "$work/bad.err"))"
grep -q "certificate does not hold" "$work/bad.err" || fail "failing certificate: no message"
grep -q '"holds": false' "$work/bad/bad-allocation.json" || fail "failing certificate: report says it holds"

finish "allocate"
