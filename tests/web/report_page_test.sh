#!/usr/bin/env bash
# exvis report writes index.html; headless Chromium opens it: the summary table has a row per
# expression and mode, every figure (fig. 1 bars, fig. 2 trajectories, fig. 3 faces) draws, no
# console errors. Built-in corpus always, the RAVDESS pairs when the shared data is present.
# Screenshots: SCREENSHOT_DIR/report_builtin.png, report_ravdess.png.
#   report_page_test.sh EXVIS SOURCE_DIR SCREENSHOT_DIR
set -euo pipefail
exvis=$1 source_dir=$2 shots=$3
source "$(dirname "$0")/browser_test_env.sh" "$source_dir" "$shots"

check() {  # check NAME CORPUS
  local name=$1 corpus=$2
  "$exvis" report "$corpus" -o "$work/$name" > /dev/null 2>&1
  node "$source_dir/web/check_page.js" "$work/$name/index.html" --screenshot "$shots/report_$name.png" \
    --canvases 10 \
    --eval "[...document.querySelectorAll('#summary tbody tr')].map(r => [...r.cells].slice(0, 3).map(c => c.textContent))" \
    --eval "[...document.querySelectorAll('h2')].map(e => e.textContent)" > "$work/$name.json" || {
    cat "$work/$name.json"
    exit 1
  }
  /usr/bin/python3 - "$work/$name.json" "$work/$name/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
rep = json.load(open(sys.argv[2]))
assert r["ok"], r["problems"]
rows, headings = r["eval"]
expected = [[e["expression"], m["mode"], "%.2f" % m["w1_ratio"]] for e in rep["expressions"] for m in e["summary"]]
assert rows == expected, (rows, expected)
for e in rep["expressions"]:
    assert any(h.startswith(e["expression"] + " (") for h in headings), headings
canvases = {c["id"]: c for c in r["canvases"]}
for i, e in enumerate(rep["expressions"]):
    ids = ["fig1-energy-%d" % i, "fig1-amplitude-%d" % i]
    ids += ["fig2-%d-%d" % (i, j) for j in range(min(4, len(e["figures"]["ic_neutral"])))]
    ids += ["fig3-%d-%d-%s" % (i, f, t) for f in range(3) for t in ("real", "transformed", "neutral")]
    for id in ids:
        assert id in canvases and canvases[id]["colours"] > 5, (id, canvases.get(id))
    # The three takes of fig. 3 are different frames: their drawings differ.
    digests = {canvases["fig3-%d-1-%s" % (i, t)]["digest"] for t in ("real", "transformed", "neutral")}
    assert len(digests) == 3, digests
print("report page:", len(rows), "summary rows,", len(canvases), "figures drawn; screenshot", r["screenshot"])
PY
}

check builtin builtin:4
if [[ -d "$source_dir/../shared/data/ravdess/actor01" ]]; then
  check ravdess "$source_dir/configs/ravdess_actor01.yaml"
fi
