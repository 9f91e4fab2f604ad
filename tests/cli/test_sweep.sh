#!/usr/bin/env bash
# kinerr sweep / merge (docs/scale-out.md): the examples/sweep-*.yaml run; the same sweep in one
# process, in 4 shards under GNU parallel and under xargs -P gives byte-identical CSV, .npy,
# sidecar and picture; an unfinished shard is refused by merge and recomputed (only it) by
# sweep --shards; a killed shard is never merged; bad shard arguments exit 2. The one-node Slurm
# array (scripts/slurm-one-node.sh) runs where slurmctld and slurmd are installed and says why
# it is skipped elsewhere.
source "$(dirname "$0")/harness.sh" "$1"
src="$2"

for example in "$src"/examples/sweep-*.yaml; do
  name=$(basename "$example" .yaml)
  if ! "$kinerr" sweep "$example" --out "$work/$name" --progress never > "$work/stdout" 2> "$work/stderr"; then
    fail "$name: $(cat "$work/stderr")"
    continue
  fi
  csv=$(ls "$work/$name"/*-sweep.csv)
  stem=${csv%.csv}
  for ext in npy json png; do [ -s "$stem.$ext" ] || fail "$name: no $stem.$ext"; done
  /usr/bin/python3 - "$stem" <<'PY' || fail "$name: .npy, sidecar and CSV disagree"
import json, sys, numpy as np
stem = sys.argv[1]
a = np.load(stem + ".npy")
side = json.load(open(stem + ".json"))
rows = [l for l in open(stem + ".csv").read().splitlines()]
assert rows[0].split(",") == side["columns"], "header"
b = np.array([[float(x) for x in r.split(",")] for r in rows[1:]])
assert a.shape == tuple(side["shape"]) == b.shape, (a.shape, side["shape"], b.shape)
assert (a == b).all(), "values"
assert (a[:, 0] == np.arange(a.shape[0])).all(), "pose column"
PY
done

# A 9-pose version of the workspace example for the shard checks.
sed 's/grid: \[\[0, 0, 1\], \[-150, 150, 11\], \[-150, 150, 11\]\]/grid: [[0, 0, 1], [-150, 150, 3], [-120, 120, 3]]/' \
  "$src/examples/sweep-3r-workspace.yaml" > "$work/small.yaml"
grep -q '\[-120, 120, 3\]' "$work/small.yaml" || fail "could not shrink the example's grid"
files="sweep-3r-sweep.csv sweep-3r-sweep.npy sweep-3r-sweep.json sweep-3r-sweep.png"
same_as_one() {  # DIR LABEL
  for f in $files; do cmp -s "$work/one/$f" "$1/$f" || fail "$2: $f differs from the one-process run"; done
}
"$kinerr" sweep "$work/small.yaml" --out "$work/one" --progress never > /dev/null || fail "one-process sweep"

parallel -j 2 "$kinerr" sweep "$work/small.yaml" --shard {}/4 --out "$work/par" --progress never ::: 1 2 3 4 \
  > /dev/null || fail "GNU parallel shards"
"$kinerr" merge "$work/small.yaml" --shards 4 --out "$work/par" > /dev/null || fail "merge after GNU parallel"
same_as_one "$work/par" "GNU parallel"

seq 1 4 | xargs -P 2 -I{} "$kinerr" sweep "$work/small.yaml" --shard {}/4 --out "$work/xa" --progress never \
  > /dev/null || fail "xargs -P shards"
"$kinerr" merge "$work/small.yaml" --shards 4 --out "$work/xa" > /dev/null || fail "merge after xargs"
same_as_one "$work/xa" "xargs -P"

# Resume: shard 2 cut in half (as a writer without atomic rename would leave it).
shard2="$work/par/sweep-3r-shard-2-of-4.csv"
head -c "$(($(wc -c < "$shard2") / 2))" "$shard2" > "$work/half" && mv "$work/half" "$shard2"
rm -f "$work/par/sweep-3r-sweep."*
"$kinerr" merge "$work/small.yaml" --shards 4 --out "$work/par" > "$work/stdout" 2> "$work/stderr"
code=$?
[ "$code" -eq 2 ] || fail "merge with a half-written shard: exit $code, expected 2"
grep -q 'shard 2/4 is missing or unfinished' "$work/stderr" || fail "merge did not name shard 2: $(cat "$work/stderr")"
[ -e "$work/par/sweep-3r-sweep.csv" ] && fail "merge with a half-written shard wrote results"
"$kinerr" sweep "$work/small.yaml" --shards 4 --out "$work/par" --progress never > /dev/null 2> "$work/stderr" \
  || fail "resume: $(cat "$work/stderr")"
[ "$(grep -c 'reusing finished shard' "$work/stderr")" -eq 3 ] || fail "resume did not reuse exactly shards 1, 3, 4: $(cat "$work/stderr")"
grep -q 'shard-2-of-4' "$work/stderr" && fail "resume reused the half-written shard 2"
same_as_one "$work/par" "resumed"

# A shard killed while computing leaves nothing that merge accepts: 10 000 poses (~10 CPU-s on
# the 2-core machine) killed after 1 s.
sed 's/grid: \[\[0, 0, 1\], \[-150, 150, 11\], \[-150, 150, 11\]\]/grid: [[0, 0, 1], [-150, 150, 100], [-150, 150, 100]]/' \
  "$src/examples/sweep-3r-workspace.yaml" > "$work/large.yaml"
grep -q '\[-150, 150, 100\]' "$work/large.yaml" || fail "could not enlarge the example's grid"
"$kinerr" sweep "$work/large.yaml" --shard 1/1 --out "$work/killed" --progress never > /dev/null 2>&1 &
pid=$!
sleep 1
kill -9 "$pid" 2> /dev/null || fail "the 10 000-pose shard ended within 1 s: the kill was not tested"
wait "$pid" 2> /dev/null
"$kinerr" merge "$work/large.yaml" --shards 1 --out "$work/killed" > /dev/null 2>&1
code=$?
[ "$code" -eq 2 ] || fail "merge accepted the shard of a killed process (exit $code)"

for bad in 0/4 5/4 -1/4 2 x/4; do
  "$kinerr" sweep "$work/small.yaml" --shard "$bad" --out "$work/bad" > /dev/null 2> "$work/stderr"
  code=$?
  [ "$code" -eq 2 ] || fail "--shard $bad: exit $code, expected 2"
  grep -q -- '--shard' "$work/stderr" || fail "--shard $bad: message does not name --shard: $(cat "$work/stderr")"
done
grep -v '^sweep:\|^  grid:\|^  picture:' "$work/small.yaml" > "$work/nosweep.yaml"
"$kinerr" sweep "$work/nosweep.yaml" --out "$work/bad" > /dev/null 2> "$work/stderr"
[ $? -eq 2 ] && grep -q 'sweep' "$work/stderr" || fail "a configuration without sweep: $(cat "$work/stderr")"

bash "$src/scripts/slurm-one-node.sh" "$kinerr" "$work/small.yaml" "$work/slurm" > "$work/slurm.log" 2>&1
code=$?
if [ "$code" -eq 77 ]; then
  echo "skipped: one-node Slurm: $(tail -n 1 "$work/slurm.log")"
elif [ "$code" -ne 0 ]; then
  fail "one-node Slurm array: $(tail -n 5 "$work/slurm.log")"
else
  same_as_one "$work/slurm" "Slurm array"
fi

finish test_sweep
