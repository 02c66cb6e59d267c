#!/usr/bin/env bash
# The viewer page exvis say writes plays the synthesized neutral and expressive faces: opened in
# headless Chromium (web/check_page.js), its canvases draw and the frame slider moves the faces.
#   say_page_test.sh EXVIS SOURCE_DIR
set -euo pipefail
exvis=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exvis" say "Kids are talking by the door" -e happy -o "$work/kids.glb" > "$work/say.log"
grep -q "kids.html" "$work/say.log"
[[ -s "$work/kids.html" ]]
node "$src/web/check_page.js" "$work/kids.html" --screenshot "$work/kids.png" \
  --slider '#frame' > "$work/check.json"
echo "say page: all checks passed"
