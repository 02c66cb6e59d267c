#!/usr/bin/env bash
# exvis abtest score: the paper's forced-choice result (14 viewers x 8 pairs, 43 real takes
# picked) gives one-sided p 0.9948 and two-sided p 0.0178; malformed answers fail naming the
# file and trial.
#   report_abtest_score_test.sh EXVIS
set -euo pipefail
exvis=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# 14 answers files of 8 trials; viewer v picks the real take in trials 0..c_v-1, c summing to 43.
counts=(3 3 3 3 3 3 3 3 3 3 3 3 3 4)
files=()
for v in "${!counts[@]}"; do
  f="$work/answers-$v.json"
  {
    printf '{"exvis_abtest": 1, "viewer": "v%02d", "trials": [' "$v"
    for t in 0 1 2 3 4 5 6 7; do
      side=$([[ $((t % 2)) == 0 ]] && echo left || echo right)
      other=$([[ $side == left ]] && echo right || echo left)
      choice=$([[ $t -lt ${counts[$v]} ]] && echo "$side" || echo "$other")
      [[ $t -gt 0 ]] && printf ', '
      printf '{"name": "p%d", "real_side": "%s", "choice": "%s"}' "$t" "$side" "$choice"
    done
    printf ']}\n'
  } > "$f"
  files+=("$f")
done
"$exvis" abtest score "${files[@]}" --json "$work/score.json" > "$work/out"
cat "$work/out"
grep -q "14 viewers, 43 of 112 real takes picked" "$work/out"
grep -q "one-sided (viewers pick the real take more often than chance): p = 0.9948" "$work/out"
grep -q "two-sided (viewers' picks differ from chance either way):      p = 0.0178" "$work/out"
grep -q "transformed take for the real one significantly often" "$work/out"
# Trial t is picked right by the viewers with more than t picks: pair p0 by all 14, p3 by 1 (v13).
grep -q "per pair (real take picked / shown): p0 14/14; p1 14/14; p2 14/14; p3 1/14; p4 0/14;" "$work/out"
/usr/bin/python3 - "$work/score.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b = s["binomial"]
assert s["correct"] == 43 and s["trials"] == 112 and len(s["viewers"]) == 14
assert sum(p["correct"] for p in s["pairs"]) == 43 and all(p["trials"] == 14 for p in s["pairs"])
assert abs(b["p_one_sided"] - 0.9948) < 5e-5 and abs(b["p_two_sided"] - 0.0178) < 5e-5, b
PY

# An unanswered trial, a bad side, and a 'correct' that contradicts the sides.
sed 's/"choice": "[a-z]*"}]}/"choice": null}]}/' "$work/answers-0.json" > "$work/unanswered.json"
if "$exvis" abtest score "$work/unanswered.json" 2> "$work/err"; then echo "accepted an unanswered trial" >&2; exit 1; fi
grep -q "unanswered.json: trials\[7\].choice: expected \"left\" or \"right\" (the pair was not answered)" "$work/err"
sed 's/"real_side": "left", "choice": "left"}/"real_side": "top", "choice": "left"}/' "$work/answers-0.json" > "$work/side.json"
if "$exvis" abtest score "$work/side.json" 2> "$work/err"; then echo "accepted side 'top'" >&2; exit 1; fi
grep -q "side.json: trials\[0\].real_side: expected \"left\" or \"right\", got \"top\"" "$work/err"
sed 's/"choice": "left"}/"choice": "left", "correct": false}/' "$work/answers-0.json" > "$work/contra.json"
if "$exvis" abtest score "$work/contra.json" 2> "$work/err"; then echo "accepted a contradicting 'correct'" >&2; exit 1; fi
grep -q "contra.json: trials\[0\].correct: says false but choice 'left' and real_side 'left' say otherwise" "$work/err"

# A seed that is not a whole number in a string, a seeded trial without its pair index, and a
# pair answered twice in one file are refused naming the file and the key or both trials.
refuse() {  # refuse NAME SED-SCRIPT EXPECTED-MESSAGE
  sed -E "$2" "$work/answers-0.json" > "$work/$1.json"
  if "$exvis" abtest score "$work/$1.json" 2> "$work/err"; then
    echo "accepted $1.json" >&2; exit 1
  fi
  grep -qF "$1.json: $3" "$work/err" || { cat "$work/err" >&2; exit 1; }
}
refuse seed_suffix 's/"viewer"/"seed": "7abc", "viewer"/' 'seed: expected a whole number, got "7abc"'
refuse seed_negative 's/"viewer"/"seed": "-1", "viewer"/' 'seed: expected a whole number, got "-1"'
refuse seed_number 's/"viewer"/"seed": 7, "viewer"/' 'seed: expected a string'
refuse seed_no_pair 's/"viewer"/"seed": "7", "viewer"/' 'trials[0].pair: expected an integer'
refuse twice_named 's/"name": "p3"/"name": "p0"/' "trials[0] and trials[3] both answer 'p0'"
refuse twice_index 's/"name": "p([0-9])"/"pair": \1/g; s/"pair": 5/"pair": 2/' \
  'trials[2] and trials[5] both answer pair 2'
echo "abtest score: ok"
