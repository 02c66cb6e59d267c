#!/usr/bin/env bash
# exvis train | eval | inspect end to end on the real RAVDESS corpus manifest:
# byte-identical bundles from the same inputs, no overwrite without --force, a failed training
# leaves no bundle, eval writes a JSON report with every mode, inspect reads the bundle back.
#   train_eval_test.sh EXVIS SOURCE_DIR        (exit 77 = skipped: no shared data)
set -euo pipefail
exvis=$1
src=$2
corpus="$src/configs/ravdess_actor01.yaml"
if [[ ! -d "$src/../shared/data/ravdess/actor01" && -z "${EXVIS_SHARED_DATA:-}" ]]; then
  echo "skipped: shared data folder not found beside the repository"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
check() { passed=$((passed + 1)); }

"$exvis" train "$corpus" -e happy -o "$work/a.bundle" > "$work/train.log" 2>&1
"$exvis" train "$corpus" -e happy -o "$work/b.bundle" > /dev/null 2>&1
diff -r "$work/a.bundle" "$work/b.bundle"
check

# No overwrite without --force; the first bundle is untouched.
before=$(sha256sum "$work/a.bundle/bundle.yaml")
if "$exvis" train "$corpus" -e happy -o "$work/a.bundle" 2> "$work/err"; then
  echo "an existing bundle was overwritten without --force" >&2; exit 1
fi
grep -q "exists already; not overwriting it (use --force)" "$work/err"
[[ $(sha256sum "$work/a.bundle/bundle.yaml") == "$before" ]]
"$exvis" train "$corpus" -e sad -o "$work/a.bundle" --force > /dev/null 2>&1
grep -q "^expression: sad" "$work/a.bundle/bundle.yaml"
check

# A corpus whose take is broken: clear error naming the file and line, and no bundle at all.
sed -e 's|01-01-03-02-01-01-01.csv|missing-take.csv|' -e "s|\.\./\.\./shared|$src/../shared|" "$corpus" > "$work/broken.yaml"
if "$exvis" train "$work/broken.yaml" -e happy -o "$work/broken.bundle" 2> "$work/err"; then
  echo "training on a corpus with a missing take succeeded" >&2; exit 1
fi
grep -q "pairs\[0\].expressive" "$work/err"
grep -q "missing-take.csv" "$work/err"
[[ ! -e "$work/broken.bundle" ]]
[[ -z $(ls "$work" | grep -v -e '^a.bundle$' -e '^b.bundle$' -e '^train.log$' -e '^err$' -e '^broken.yaml$') ]]
check

# eval: the table on stdout and every number in JSON.
"$exvis" eval "$corpus" --json "$work/report.json" > "$work/eval.txt"
grep -q "leave-one-out, expression 'happy', 4 folds" "$work/eval.txt"
grep -q "leave-one-out, expression 'sad', 4 folds" "$work/eval.txt"
/usr/bin/python3 - "$work/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
names = [e["expression"] for e in r["expressions"]]
assert names == ["happy", "sad"], names
for e in r["expressions"]:
    modes = {s["mode"]: s for s in e["summary"]}
    assert set(modes) == {"paper", "level", "offset", "level-dyn"}, modes.keys()
    assert modes["level"]["w1_ratio"] < 0.8 < modes["paper"]["w1_ratio"], modes
    assert len(e["folds"]) == 16
PY
check

"$exvis" inspect "$work/b.bundle" > "$work/inspect.txt"
grep -q "expression      happy (default mode level)" "$work/inspect.txt"
grep -q "frames          204 values (68 points)" "$work/inspect.txt"
check
echo "$passed passed, 0 failed"
