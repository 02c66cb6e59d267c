#!/usr/bin/env bash
# exvis demo writes the viewer page; headless Chromium opens it and checks it as a person would:
# the three faces and the three figures draw, the frame slider moves the faces, play works, no
# console errors. The screenshot is kept in SCREENSHOT_DIR/demo_viewer.png.
#   viewer_page_test.sh EXVIS SOURCE_DIR SCREENSHOT_DIR
set -euo pipefail
exvis=$1 source_dir=$2 shots=$3
source "$(dirname "$0")/browser_test_env.sh" "$source_dir" "$shots"
"$exvis" demo --out "$work/out" --sentences 4 --vertices 1500 > "$work/demo.log"
page=$(ls "$work"/out/*.html)
[[ $(grep -c "open this page in a browser" "$work/demo.log") == 1 ]]
node "$source_dir/web/check_page.js" "$page" --screenshot "$shots/demo_viewer.png" \
  --canvases 6 --slider '#frame' --click '#play' \
  --eval "[...document.querySelectorAll('.view h2')].map(e => e.textContent)" > "$work/check.json" || {
  cat "$work/check.json"
  exit 1
}
/usr/bin/python3 - "$work/check.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["ok"], r["problems"]
views = [c for c in r["canvases"] if c["id"] and c["id"].startswith("view")]
assert len(views) == 3 and all(c["colours"] > 10 for c in views), views
figs = [c for c in r["canvases"] if c["id"] in ("fig1-energy", "fig1-amplitude", "fig2")]
assert len(figs) == 3 and all(c["colours"] > 10 for c in figs), figs
assert all(m["changed_canvases"] >= 3 for m in r["slider"]["moves"]), r["slider"]
labels = r["eval"][0]
assert labels[0] == "neutral" and "transformed" not in labels[0] and len(labels) == 3, labels
print("viewer page: 3 views and 3 figures drawn, slider moves the faces; screenshot", r["screenshot"])
PY
