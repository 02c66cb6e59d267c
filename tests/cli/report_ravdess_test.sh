#!/usr/bin/env bash
# exvis report on the real RAVDESS actor-01 pairs: the leave-one-out numbers in report.json are
# exactly those of exvis eval, and the report's own measures are there for happy and sad.
#   report_ravdess_test.sh EXVIS SOURCE_DIR        (exit 77 = skipped: no shared data)
set -euo pipefail
exvis=$1
src=$2
if [[ ! -d "$src/../shared/data/ravdess/actor01" && -z "${EXVIS_SHARED_DATA:-}" ]]; then
  echo "skipped: shared data folder not found beside the repository"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exvis" report "$src/configs/ravdess_actor01.yaml" -o "$work/out" > "$work/stdout" 2> /dev/null
"$exvis" eval "$src/configs/ravdess_actor01.yaml" --json "$work/eval.json" > /dev/null 2>&1
/usr/bin/python3 - "$work/out/report.json" "$work/eval.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
ev = json.load(open(sys.argv[2]))
assert [e["expression"] for e in r["expressions"]] == ["happy", "sad"]
for e, x in zip(r["expressions"], ev["expressions"]):
    assert e["pairs"] == 4
    for m, y in zip(e["summary"], x["summary"]):
        assert m["mode"] == y["mode"]
        for key in ("w1_ratio", "in_range", "in_range_neutral", "energy_error", "mouth_r", "lip_corner_r"):
            assert m[key] == y[key], (e["expression"], m["mode"], key, m[key], y[key])
        assert m["closures"] == 0 and m["closures_kept_share"] is None  # no annotation
        assert m["vertex_rmse"] > 0 and m["vertex_rmse_neutral"] > 0
    level = e["summary"][1]
    assert level["mode"] == "level" and level["vertex_rmse"] < level["vertex_rmse_neutral"], level
    assert e["neutral_vs_expressive"]["trials"] == 8
print("RAVDESS report: leave-one-out numbers identical to exvis eval")
PY
grep -q "^| sad | level-dyn |" "$work/stdout"
