#!/usr/bin/env bash
# CLI end to end: a good configuration writes every promised file (numpy can read the densities
# and the sidecars name the axes); bad configurations exit with code 2, a one-line message naming
# the field, and leave no output behind.
source "$(dirname "$0")/harness.sh" "$1"
source_dir="$2"

cat > "$work/good.yaml" <<'YAML'
name: two-link
units: {length: cm, angle: deg}
chain:
  links:
    - {length: 100, nominal_angle: 20, joint_error: {family: wrapped_normal, stddev: 25}}
    - {length: 80, nominal_angle: 40, joint_error: {family: wrapped_normal, stddev: 35}}
    - {length: 60, nominal_angle: -30, joint_error: {family: wrapped_normal, stddev: 30}}
fourier:
  band_limit: 16
  p_grid: {rule: gauss_legendre, p_max: 1.0, panels: 40, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 1000000, seed: 7}
grids:
  cartesian: {x: [-250, 250], y: [-250, 250], count: 48}
  orientation: {count: 36}
YAML
if ! "$kinerr" run "$work/good.yaml" --out "$work/out" > "$work/stdout" 2> "$work/stderr"; then
  fail "good config exited non-zero: $(cat "$work/stderr")"
fi
for f in two-link-fourier-cartesian.npy two-link-fourier-cartesian.json two-link-monte_carlo-cartesian.npy \
         two-link-fourier-orientation.npy two-link-report.json two-link-position.png two-link-orientation.png; do
  [ -s "$work/out/$f" ] || fail "missing output $f"
done
if ! /usr/bin/python3 - "$work/out" <<'PY'
import json, sys, numpy as np
d = sys.argv[1]
a = np.load(f"{d}/two-link-fourier-cartesian.npy")
meta = json.load(open(f"{d}/two-link-fourier-cartesian.json"))
assert a.shape == (48, 48) and a.dtype == np.float64, a.shape
assert [ax["name"] for ax in meta["axes"]] == ["x", "y"], meta["axes"]
assert meta["axes"][0]["unit"] == "cm"
assert meta["method"] == "fourier" and "normalisation" in meta
step = meta["axes"][0]["step"] * meta["axes"][1]["step"]
mass = a.sum() * step
assert abs(mass - 1) < 0.01, mass
mc = np.load(f"{d}/two-link-monte_carlo-cartesian.npy")
l1 = np.abs(a - mc).sum() * step
# Expected L1 of pure sampling noise: sqrt(2/pi) sum_i sqrt(q_i (1 - q_i) / N) over cell
# probabilities q_i. Fourier point values at cell centres differ from cell averages on these
# 10.4 cm cells by about 0.055 in L1 (measured against 4e6 samples, falling to 0.02-0.03 on
# 5.2 cm cells), so 0.07 is allowed on top of the noise.
n = 1_000_000
q = mc * step
noise = np.sqrt(2 / np.pi) * np.sqrt(q * (1 - q) / n).sum()
assert l1 < noise + 0.07, (l1, noise)
PY
then fail "python check of the outputs"; fi
grep -q "L1(fourier, monte_carlo)" "$work/stdout" || fail "summary table lacks the L1 line: $(cat "$work/stdout")"

# Bad configurations: exit 2, one line naming the field, nothing written.
check_bad() {
  local name="$1" field="$2" body="$3"
  printf '%s\n' "$body" > "$work/$name.yaml"
  "$kinerr" run "$work/$name.yaml" --out "$work/bad-$name" > /dev/null 2> "$work/$name.err"
  local code=$?
  [ "$code" = 2 ] || fail "$name: exit code $code, expected 2"
  [ "$(wc -l < "$work/$name.err")" = 1 ] || fail "$name: message is not one line: $(cat "$work/$name.err")"
  grep -qF -- "$field" "$work/$name.err" || fail "$name: message does not name $field: $(cat "$work/$name.err")"
  grep -qF -- "$name.yaml" "$work/$name.err" || fail "$name: message does not name the file"
  [ ! -e "$work/bad-$name" ] || [ -z "$(ls -A "$work/bad-$name")" ] || fail "$name: left output behind"
}
units="units: {length: m, angle: deg}"
check_bad malformed "malformed YAML" "chain: [oops"
check_bad unknown_key "chain.link" "$units
chain: {link: []}
grids: {orientation: {count: 4}}"
check_bad negative_stddev "links[0].joint_error.stddev" "$units
chain: {links: [{length: 1, joint_error: {family: wrapped_normal, stddev: -1}}]}
grids: {orientation: {count: 4}}"
check_bad nan_angle "links[0].nominal_angle" "$units
chain: {links: [{length: 1, nominal_angle: .nan}]}
grids: {orientation: {count: 4}}"
check_bad impossible_grid "grids.cartesian.count" "$units
chain: {links: [{length: 1}]}
grids: {cartesian: {x: [-1, 1], y: [-1, 1], count: 0}}"
# Error families, link errors, queries, units.
check_bad unknown_family "links[0].joint_error.family" "$units
chain: {links: [{length: 1, joint_error: {family: triangular, width: 2}}]}
grids: {orientation: {count: 4}}"
check_bad negative_width "links[0].joint_error.width" "$units
chain: {links: [{length: 1, joint_error: {family: uniform, width: -0.5}}]}
grids: {orientation: {count: 4}}"
check_bad negative_length_deviation "links[0].length_error.stddev" "$units
chain: {links: [{length: 1, length_error: {family: normal, stddev: -0.01}}]}
grids: {orientation: {count: 4}}"
printf 'x,y,theta\n' > "$work/empty-frames.csv"
check_bad empty_sample_file "links[0].end_frame_error.file" "$units
chain: {links: [{length: 1, end_frame_error: {file: $work/empty-frames.csv}}]}
grids: {orientation: {count: 4}}"
check_bad mixture_weights "links[0].joint_error.components" "$units
chain: {links: [{length: 1, joint_error: {family: mixture, components: [{weight: 0.6, family: uniform, width: 1},
                                                                        {weight: 0.3, family: von_mises, kappa: 40}]}}]}
grids: {orientation: {count: 4}}"
check_bad units_missing "units" "chain: {links: [{length: 1}]}
grids: {orientation: {count: 4}}"
check_bad units_unknown "units.length" "units: {length: furlong, angle: deg}
chain: {links: [{length: 1}]}
grids: {orientation: {count: 4}}"
check_bad eps_not_positive "queries.eps" "$units
chain: {links: [{length: 1, joint_error: {family: von_mises, stddev: 2}}]}
grids: {orientation: {count: 4}}
queries: {eps: [0.1, 0]}"

# Queries: the report holds each answer with its Monte Carlo estimate and z, the table prints them.
cat > "$work/queries.yaml" <<'YAML'
name: queries
units: {length: mm, angle: deg}
chain:
  links:
    - {length: 300, nominal_angle: 30, joint_error: {family: von_mises, stddev: 0.05}, length_error: {family: uniform, width: 0.1}}
    - {length: 200, nominal_angle: 80, joint_error: {family: uniform, width: 0.1}}
fourier: {frame: tool, band_limit: 40, p_grid: {rule: gauss_legendre, p_max: 40, panels: 6, order: 10}}
methods: {fourier: true, monte_carlo: {samples: 200000, seed: 3}}
grids: {cartesian: {x: [190.4, 192.4], y: [336.9, 338.9], count: 40}}
queries: {eps: [0.2, 0.4], delta: 0.05, hdr: [0.5, 0.9], hdr_grid: 61}
YAML
if ! "$kinerr" run "$work/queries.yaml" --out "$work/queries-out" > "$work/queries.stdout" 2> "$work/queries.stderr"; then
  fail "queries config exited non-zero: $(cat "$work/queries.stderr")"
fi
grep -q "P(|x - x0| < 0.2 mm)" "$work/queries.stdout" || fail "summary lacks the disc query: $(cat "$work/queries.stdout")"
grep -q "highest-density region 90 %" "$work/queries.stdout" || fail "summary lacks the HDR line"
if ! /usr/bin/python3 - "$work/queries-out/queries-report.json" <<'PY'
import json, sys
q = json.load(open(sys.argv[1]))["queries"]
assert q["units"] == {"length": "mm", "angle": "deg"}, q["units"]
assert len(q["disc"]) == 2 and len(q["joint"]) == 2 and len(q["hdr"]) == 2 and len(q["radii"]) == 4
for entry in q["disc"] + q["joint"]:
    assert 0 < entry["probability"] < 1 and "z" in entry and entry["standard_error"] > 0, entry
assert abs(q["joint"][0]["delta"] - 0.05) < 1e-12, "delta is reported in the file's angle unit"
assert "covariance" in q["moments"] and "monte_carlo" in q["moments"]
PY
then fail "queries report check"; fi
[ -s "$work/queries-out/queries-position.png" ] || fail "missing queries-position.png"
"$kinerr" run "$work/does-not-exist.yaml" > /dev/null 2> "$work/missing.err"
[ $? = 2 ] || fail "missing file: exit code not 2"
"$kinerr" frobnicate > /dev/null 2>&1
[ $? = 2 ] || fail "unknown subcommand: exit code not 2"

finish cli
