#!/usr/bin/env bash
# Spatial configurations through `kinerr run` (docs/validation.md, "Spatial YAML"): bad input
# exits 2 with one line naming the field and writes nothing; a small DH arm runs and writes its
# report, densities and pictures.
source "$(dirname "$0")/harness.sh" "$1"

head='units: {length: m, angle: deg}
methods: {monte_carlo: {samples: 2000, seed: 3}, gaussian: [first], so3_orientation: {band_limit: 8}}
queries: [{eps: 0.1, delta: 10}]'

# refuse ID FIELD RULE CHAIN: a config with that chain is refused and nothing is written.
refuse() {
  local id="$1" field="$2" rule="$3"
  printf '%s\nchain: %s\n' "$head" "$4" > "$work/$id.yaml"
  "$kinerr" run "$work/$id.yaml" --out "$work/$id-out" > "$work/$id.out" 2> "$work/$id.err"
  local code=$?
  [ "$code" = 2 ] || fail "$id: exit code $code, expected 2 ($(cat "$work/$id.err"))"
  [ "$(wc -l < "$work/$id.err")" = 1 ] || fail "$id: stderr is not one line: $(cat "$work/$id.err")"
  grep -qF -- "$field" "$work/$id.err" || fail "$id: message does not name '$field': $(cat "$work/$id.err")"
  grep -qF -- "$rule" "$work/$id.err" || fail "$id: message does not state '$rule': $(cat "$work/$id.err")"
  [ ! -e "$work/$id-out" ] || fail "$id: wrote $work/$id-out"
}

refuse S3y-dh-key "chain.dh[0]" "missing required key 'theta'" "{dh: [{a: 1, alpha: 0, d: 0}]}"
refuse S3y-q-length "chain.q" "has 2 values" "{dh: [{a: 1, alpha: 0, d: 0, theta: 0}], q: [1, 2]}"
refuse S3y-finite "chain.dh[0].a" "finite" "{dh: [{a: .nan, alpha: 0, d: 0, theta: 0}]}"
refuse S3y-prismatic-angle "chain.dh[0].joint_error" "is a length" \
  "{dh: [{a: 0, alpha: 0, d: 0, theta: 0, type: prismatic, joint_error: {family: von_mises, stddev: 1}}]}"
refuse S3y-urdf-file "chain.urdf" "urdf" "{urdf: none.urdf, base_link: a, tip_link: b}"

printf '%s\nname: tiny3\nchain: {dh: [{a: 0.5, alpha: 90, d: 0.1, theta: 0, joint_error: {family: wrapped_normal, stddev: 3}}, {a: 0.4, alpha: 0, d: 0, theta: 0, joint_error: {family: uniform, width: 6}}]}\n' \
  "$head" > "$work/good.yaml"
"$kinerr" run "$work/good.yaml" --out "$work/good" > "$work/good.out" 2> "$work/good.err" ||
  fail "good: exit $? ($(cat "$work/good.err"))"
for f in tiny3-report.json tiny3-angle-error-so3.npy tiny3-angle-error-monte_carlo.json tiny3-position-xy.png \
  tiny3-position-grid.npy tiny3-position-grid-se.npy tiny3-position-grid.json tiny3-position-grid-xz.png \
  tiny3-axis.png tiny3-angle-error.png; do
  [ -s "$work/good/$f" ] || fail "good: $f not written"
done
grep -qF "SO(3)" "$work/good.out" || fail "good: summary lacks the SO(3) answer: $(cat "$work/good.out")"
finish test_spatial
