#!/usr/bin/env bash
# CLI end to end: a good configuration writes every promised file (numpy can read the densities
# and the sidecars name the axes); bad configurations exit with code 2, a one-line message naming
# the field, and leave no output behind.
set -u
kinerr="$1"
source_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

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
check_bad malformed "malformed YAML" "chain: [oops"
check_bad unknown_key "chain.link" "chain: {link: []}
grids: {orientation: {count: 4}}"
check_bad negative_stddev "links[0].joint_error.stddev" "chain: {links: [{length: 1, joint_error: {family: wrapped_normal, stddev: -1}}]}
grids: {orientation: {count: 4}}"
check_bad nan_angle "links[0].nominal_angle" "chain: {links: [{length: 1, nominal_angle: .nan}]}
grids: {orientation: {count: 4}}"
check_bad impossible_grid "grids.cartesian.count" "chain: {links: [{length: 1}]}
grids: {cartesian: {x: [-1, 1], y: [-1, 1], count: 0}}"
"$kinerr" run "$work/does-not-exist.yaml" > /dev/null 2> "$work/missing.err"
[ $? = 2 ] || fail "missing file: exit code not 2"
"$kinerr" frobnicate > /dev/null 2>&1
[ $? = 2 ] || fail "unknown subcommand: exit code not 2"

if [ "$failures" = 0 ]; then echo "cli: all checks passed"; exit 0; fi
echo "cli: $failures failure(s)"; exit 1
