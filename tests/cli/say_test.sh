#!/usr/bin/env bash
# exvis say end to end: text through espeak-ng and phones from a TextGrid, built-in and saved
# expression bundles, the example pipeline configs/say_happy.yaml, and the error messages.
#   say_test.sh EXVIS SOURCE_DIR
set -euo pipefail
exvis=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
validator="$src/formats/tools/gltf_validator/validate.js"
validate() {  # every file passes the Khronos glTF validator with no errors
  node "$validator" "$@" > "$work/report.json"
  /usr/bin/python3 - "$work/report.json" <<'PY'
import json, sys
for r in json.load(open(sys.argv[1])):
    assert r["issues"]["numErrors"] == 0, (r["uri"], r["issues"]["messages"][:3])
PY
}
expect_error() {  # expect_error "message part" command...
  local want=$1; shift
  if "$@" > "$work/out.txt" 2> "$work/err.txt"; then
    echo "succeeded but should fail: $*" >&2; exit 1
  fi
  grep -qF -- "$want" "$work/err.txt" || { echo "expected '$want' in:" >&2; cat "$work/err.txt" >&2; exit 1; }
}

# Text -> phones and voice -> neutral face -> happy and sad, with the bundles saved.
"$exvis" say "Kids are talking by the door" -e happy -e sad -o "$work/a/kids.glb" --no-page \
  --save-viseme-model "$work/v.visemes" --save-expressions "$work/bundles" > "$work/say.log"
for f in kids.glb kids_neutral.glb kids_sad.glb kids.wav; do [[ -s "$work/a/$f" ]]; done
[[ $(head -c 4 "$work/a/kids.wav") == RIFF ]]
grep -q "^18 phone segments, 50 frames at 30 fps" "$work/say.log"
validate "$work/a/kids.glb" "$work/a/kids_neutral.glb" "$work/a/kids_sad.glb"
# Deterministic: the same command gives the same face.
"$exvis" say "Kids are talking by the door" -e happy -o "$work/b/kids.glb" --no-page > /dev/null
cmp "$work/a/kids.glb" "$work/b/kids.glb"
cmp "$work/a/kids_neutral.glb" "$work/b/kids_neutral.glb"

# Phones from a TextGrid, with the saved viseme model and a saved expression bundle.
cat > "$work/map.TextGrid" <<'TG'
File type = "ooTextFile"
Object class = "TextGrid"

0
1.2
<exists>
1
"IntervalTier"
"phones"
0
1.2
9
0
0.3
""
0.3
0.38
"B"
0.38
0.55
"AA1"
0.55
0.62
"B"
0.62
0.75
"AA1"
0.75
0.85
"M"
0.85
1.0
"AE1"
1.0
1.08
"P"
1.08
1.2
""
TG
"$exvis" say --phones "$work/map.TextGrid" --viseme-model "$work/v.visemes" \
  -e "$work/bundles/happy.bundle" -o "$work/c/map.glb" --no-page > "$work/say2.log"
grep -q "^9 phone segments, 36 frames at 30 fps" "$work/say2.log"
[[ ! -e "$work/c/map.wav" ]]
validate "$work/c/map.glb" "$work/c/map_neutral.glb"

# The example pipeline, pointed at the bundles just saved.
"$exvis" run "$src/configs/say_happy.yaml" --set neutral.bundle="$work/v.visemes" \
  --set happy.bundle="$work/bundles/happy.bundle" --set glb.path="$work/d/happy.glb" \
  --set neutral_glb.path="$work/d/neutral.glb" --set neutral.wav="$work/d/voice.wav" > /dev/null
validate "$work/d/happy.glb" "$work/d/neutral.glb"
cmp "$work/d/voice.wav" "$work/a/kids.wav"

# Errors.
expect_error "nothing to say: the text is empty" "$exvis" say "   " -o "$work/e.glb"
expect_error "nothing to say: give TEXT or --phones FILE" "$exvis" say -o "$work/e.glb"
expect_error "give either TEXT or --phones FILE, not both" \
  "$exvis" say "hello" --phones "$work/map.TextGrid" -o "$work/e.glb"
sed 's/"M"/"QQ"/' "$work/map.TextGrid" > "$work/bad.TextGrid"
expect_error "segment 5 (0.750-0.850 s): unknown phone 'QQ'" \
  "$exvis" say --phones "$work/bad.TextGrid" --viseme-model "$work/v.visemes" -o "$work/e.glb"
"$exvis" say --phones "$work/bad.TextGrid" --viseme-model "$work/v.visemes" --unknown-as-silence \
  -o "$work/e/quiet.glb" --no-page > /dev/null
expect_error "--expression 'nosuch'" "$exvis" say "hello" -e nosuch -o "$work/e.glb" --no-page
expect_error "exists already" "$exvis" say "hello" --save-viseme-model "$work/v.visemes" \
  -o "$work/e.glb" --no-page
[[ ! -e "$work/e.glb" ]]
echo "say: all checks passed"
