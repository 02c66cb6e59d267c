#!/usr/bin/env bash
# exvis abtest make writes the forced-choice page; headless Chromium answers every pair (once
# started from the URL with a viewer name, once through the start form), downloads the answers,
# and exvis abtest score reads them back: the sides the page showed are the ones the seed gives,
# each viewer gets a different left/right order, and the count of real picks is right.
# Screenshot: SCREENSHOT_DIR/abtest_trial.png (the first pair playing).
#   abtest_page_test.sh EXVIS SOURCE_DIR SCREENSHOT_DIR
set -euo pipefail
exvis=$1 source_dir=$2 shots=$3
source "$(dirname "$0")/browser_test_env.sh" "$source_dir" "$shots"
"$exvis" abtest make builtin:4 -e happy --seed 7 -o "$work/test.html" > "$work/make.log"
grep -q "4 pairs of 'happy'" "$work/make.log"
check="$source_dir/web/check_page.js"

# The first pair plays: both faces draw and move.
node "$check" "file://$work/test.html#viewer=alice" --screenshot "$shots/abtest_trial.png" --canvases 2 \
  --eval "document.getElementById('progress').textContent" > "$work/trial.json" || { cat "$work/trial.json"; exit 1; }
/usr/bin/python3 -c "
import json; r = json.load(open('$work/trial.json'))
assert r['ok'], r['problems']
assert r['eval'][0] == 'Pair 1 of 4', r['eval']
assert {c['id'] for c in r['canvases'] if c['colours'] > 5} == {'left', 'right'}, r['canvases']
"

# alice answers 'left' four times from the URL; the second viewer uses the start form.
node "$check" "file://$work/test.html#viewer=alice" --screenshot "$work/alice.png" \
  --click '#choose-left' --click '#choose-left' --click '#choose-left' --click '#choose-left' \
  --click '#download' --download --eval "window.EXVIS_DONE === true" > "$work/alice.json" || { cat "$work/alice.json"; exit 1; }
node "$check" "$work/test.html" --screenshot "$work/second.png" --canvases 0 --click '#start' \
  --click '#choose-right' --click '#choose-right' --click '#choose-right' --click '#choose-right' \
  --click '#download' --download > "$work/second.json" || { cat "$work/second.json"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
sides = {}
for name, viewer, choice in (("alice", "alice", "left"), ("second", "viewer 1", "right")):
    r = json.load(open("%s/%s.json" % (work, name)))
    assert r["ok"], r["problems"]
    a = json.loads(r["download"]["text"])
    assert r["download"]["name"] == "answers-%s.json" % viewer.replace(" ", "_"), r["download"]["name"]
    assert a["viewer"] == viewer and a["seed"] == "7" and a["expression"] == "happy", a
    trials = a["trials"]
    assert len(trials) == 4 and sorted(t["pair"] for t in trials) == [0, 1, 2, 3], trials
    assert all(t["choice"] == choice and t["correct"] == (t["real_side"] == choice) for t in trials), trials
    sides[viewer] = {t["pair"]: t["real_side"] for t in trials}
    open("%s/answers-%s.json" % (work, name), "w").write(r["download"]["text"])
assert sides["alice"] != sides["viewer 1"], sides
PY
"$exvis" abtest score "$work/answers-alice.json" "$work/answers-second.json" > "$work/score.txt"
expected=$(/usr/bin/python3 -c "
import json
n = 0
for f in ('alice', 'second'):
    n += sum(t['correct'] for t in json.load(open('$work/answers-' + f + '.json'))['trials'])
print(n)")
grep -q "2 viewers, $expected of 8 real takes picked" "$work/score.txt"
# A side changed after the test fails the check against the seed.
/usr/bin/python3 -c "
import json
a = json.load(open('$work/answers-alice.json'))
t = a['trials'][0]
t['real_side'] = 'right' if t['real_side'] == 'left' else 'left'
t['correct'] = t['real_side'] == t['choice']
json.dump(a, open('$work/tampered.json', 'w'))"
if "$exvis" abtest score "$work/tampered.json" 2> "$work/err"; then echo "tampered answers accepted" >&2; exit 1; fi
grep -q "is not the side the test with seed 7 showed viewer 'alice'" "$work/err"
echo "abtest page: every pair answered by two viewers, answers downloaded and scored ($expected of 8)"
