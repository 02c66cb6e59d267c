#!/usr/bin/env bash
# exvis corpus make: the built-in corpus on disk is a corpus exvis trains on, with its truth, and
# an existing folder is never overwritten without --force.
#   corpus_make_test.sh EXVIS
set -euo pipefail
exvis=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$exvis" corpus make --help | grep -q -- "--sentences" || fail "--help lists no options"
"$exvis" corpus make --out "$work/c" --sentences 3 --vertices 800 --expressions happy,sad > "$work/log" 2>&1
for f in corpus.yaml face.obj takes/s01_neutral.npy takes/s03_sad.npy takes/s02_neutral.TextGrid \
         truth/s01_happy.warp.npy truth/s01_happy.speech.npy truth/s02_sad.intensity.npy; do
  [[ -s $work/c/$f ]] || fail "missing $f"
done
[[ $(grep -c "expression: happy" "$work/c/corpus.yaml") == 3 ]] || fail "expected 3 happy pairs"
grep -q '"phones"' "$work/c/takes/s01_neutral.TextGrid" || fail "no phones tier"
/usr/bin/python3 - "$work/c" <<'PY'
import sys, numpy as np
d = sys.argv[1]
for s in ("s01", "s02", "s03"):
    n = np.load(f"{d}/takes/{s}_neutral.npy")
    e = np.load(f"{d}/takes/{s}_happy.npy")
    w = np.load(f"{d}/truth/{s}_happy.warp.npy")
    assert n.ndim == 3 and n.shape[2] == 3 and n.dtype == np.float32, n.shape
    assert w.shape[0] == e.shape[0], (w.shape, e.shape)
    assert np.all(np.diff(w) > 0), "warp not increasing"           # a time warp is monotone
    assert abs(w[-1] - (n.shape[0] - 1) / 30.0) < 0.1, (w[-1], n.shape)  # ends where neutral ends
    assert np.all(np.load(f"{d}/truth/{s}_neutral.intensity.npy") == 0)
PY
"$exvis" train "$work/c/corpus.yaml" -e sad -o "$work/sad.bundle" > "$work/train.log" 2>&1 ||
  { cat "$work/train.log"; fail "train on the written corpus"; }
[[ -f $work/sad.bundle/bundle.yaml ]] || fail "no bundle"

# An existing corpus is kept unless --force.
before=$(cat "$work/c/corpus.yaml" | sha256sum)
if "$exvis" corpus make --out "$work/c" --sentences 2 > "$work/log" 2>&1; then fail "overwrote without --force"; fi
grep -q "exists and is not empty; use --force" "$work/log" || fail "unclear refusal: $(cat "$work/log")"
[[ $(cat "$work/c/corpus.yaml" | sha256sum) == "$before" ]] || fail "refusal changed the corpus"
"$exvis" corpus make --out "$work/c" --sentences 2 --expressions angry --landmarks --force > /dev/null 2>&1
[[ ! -e $work/c/face.obj && ! -e $work/c/takes/s03_neutral.npy ]] || fail "--force left old files"
/usr/bin/python3 -c "import numpy as np, sys; a = np.load(sys.argv[1]); assert a.shape[1:] == (68, 3), a.shape" \
  "$work/c/takes/s02_angry.npy"
ls "$work" | grep -q "tmp" && fail "staging folder left behind"

# Bad options are refused by name.
set +e
"$exvis" corpus make --out "$work/d" --expressions joy > "$work/log" 2>&1
rc=$?
set -e
[[ $rc == 2 ]] || fail "unknown expression: exit $rc"
grep -q "joy" "$work/log" || fail "unknown expression not named"
echo "corpus make: written corpus trains; truth consistent; refusal and --force work"
