#!/usr/bin/env bash
# exvis report on the built-in corpus: report.json holds every expression and mode with the
# report's measures, summary.md is the table the JSON carries, the page is written, and bad
# corpus spellings fail naming what was expected.
#   report_builtin_test.sh EXVIS
set -euo pipefail
exvis=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$exvis" report builtin:5 -o "$work/out" > "$work/stdout" 2> "$work/stderr"
for f in report.json summary.md index.html; do [[ -s $work/out/$f ]]; done
grep -q "^| happy | level |" "$work/stdout"
/usr/bin/python3 - "$work/out" <<'PY'
import json, math, sys
out = sys.argv[1]
r = json.load(open(out + "/report.json"))
assert r["corpus"] == "builtin:5", r["corpus"]
assert open(out + "/summary.md").read() == r["summary_table"]
assert [e["expression"] for e in r["expressions"]] == ["happy", "sad", "angry"]
for e in r["expressions"]:
    assert e["pairs"] == 5
    modes = [m["mode"] for m in e["summary"]]
    assert modes == ["paper", "level", "offset", "level-dyn"], modes
    for m in e["summary"]:
        for key in ("w1_ratio", "in_range", "mouth_r", "lip_corner_r", "vertex_rmse", "closures_kept_share"):
            assert isinstance(m[key], float) and math.isfinite(m[key]), (key, m[key])
        for test in ("real_vs_transformed", "forced_choice"):
            t = m[test]
            assert 0 <= t["correct"] <= t["trials"] and 0 < t["p_two_sided"] <= 1 and 0 < t["p_one_sided"] <= 1
        assert m["forced_choice"]["trials"] == 5 and m["real_vs_transformed"]["trials"] == 10
    assert len(e["folds"]) == 5 * 4
    assert all("vertex_rmse" in f and "per_component" in f for f in e["folds"])
    level = e["summary"][1]
    # Known truth of the generator: the transformed take is nearer the unseen expressive one.
    assert level["vertex_rmse"] < level["vertex_rmse_neutral"], level
    fig = e["figures"]
    assert len(fig["front_neutral"]) == 3 and len(fig["front_neutral"][0]) == 68
    assert len(fig["ic_neutral"][0]) == len(fig["ic_transformed"][0]) == len(fig["ic_expressive"][0])
print("report.json: 3 expressions x 4 modes, every measure present")
PY

# One expression only, and one mode (figs. 2 and 3 then show that mode).
"$exvis" report builtin:4 -e sad --mode offset -o "$work/sad" > /dev/null 2>&1
/usr/bin/python3 -c "
import json, sys
r = json.load(open('$work/sad/report.json'))
assert [e['expression'] for e in r['expressions']] == ['sad']
assert [m['mode'] for m in r['expressions'][0]['summary']] == ['offset']
assert r['expressions'][0]['figures']['mode'] == 'offset'
"

# Speech points given explicitly: the 68-landmark defaults give the same numbers; points outside
# the frames are refused naming them.
"$exvis" report builtin:4 -e sad --mode offset --mouth-points 62,66 --lip-corner-points 48,54 \
  -o "$work/points" > /dev/null 2>&1
cmp "$work/sad/report.json" "$work/points/report.json"
"$exvis" report builtin:4 -e sad --mode offset --mouth-points 51,57 -o "$work/outer" > /dev/null 2>&1
if cmp -s "$work/sad/report.json" "$work/outer/report.json"; then
  echo "the outer-lip mouth points changed nothing" >&2; exit 1
fi
if "$exvis" report builtin:4 --mouth-points 62,700 -o "$work/bad" 2> "$work/err"; then
  echo "mouth point 700 of 68 accepted" >&2; exit 1
fi
grep -q "speech measure points 62 and 700 are outside the 68 points of the frames" "$work/err"
if "$exvis" report builtin:2 -o "$work/bad" 2> "$work/err"; then echo "builtin:2 accepted" >&2; exit 1; fi
grep -q "expected builtin:N with N sentences in \[3, 40\]" "$work/err"
if "$exvis" report builtin:4 --figure-mode paper --mode level -o "$work/bad" 2> "$work/err"; then
  echo "a figure mode that is not evaluated was accepted" >&2; exit 1
fi
grep -q "figure mode 'paper' is not among the evaluated modes" "$work/err"
[[ ! -e $work/bad/report.json ]]

# A manifest whose takes were not captured at one rate (timestamps at 30 and 25 fps) is refused
# naming the manifest, the pair and both rates; 29.97 and 30 fps pass as one rate.
mkdir "$work/rates"
/usr/bin/python3 - "$work/rates" <<'PY'
import math, sys
d = sys.argv[1]
header = ["frame", "timestamp"] + [f"{a}_{i}" for a in "XYZ" for i in range(68)]
def take(name, fps, phase):
    with open(f"{d}/{name}.csv", "w") as f:
        f.write(", ".join(header) + "\n")
        for t in range(40):
            xs = [i + math.sin(0.3 * t + i + phase) for i in range(68)]
            ys = [2 * i + math.cos(0.2 * t + i) for i in range(68)]
            zs = [500 + math.sin(0.1 * t * i) for i in range(68)]
            values = [str(t + 1), f"{t / fps:.3f}"] + [f"{v:.3f}" for v in xs + ys + zs]
            f.write(", ".join(values) + "\n")
lines = ["format: openface_csv", "pairs:"]
for p in range(3):
    take(f"n{p}", 30.0, p)
    take(f"e{p}", 25.0 if p == 2 else 29.97, p + 0.5)
    lines += [f"  - name: s{p}", "    expression: happy", f"    neutral: n{p}.csv",
              f"    expressive: e{p}.csv"]
open(f"{d}/corpus.yaml", "w").write("\n".join(lines) + "\n")
PY
if "$exvis" report "$work/rates/corpus.yaml" -o "$work/bad" 2> "$work/err"; then
  echo "takes at 30 and 25 fps accepted" >&2; exit 1
fi
grep -q "corpus.yaml: pair 's2': the expressive take runs at 25 fps, the first take at 30 fps" \
  "$work/err"
echo "report on the built-in corpus: ok"
