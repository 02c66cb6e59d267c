#!/usr/bin/env bash
# exvis batch killed with SIGKILL mid-run, then run again: nothing lost, nothing done twice,
# nothing half-written. Also: the exit code says when items failed, and a JSON Lines manifest
# gives the same outputs as the CSV one.
#   batch_resume_test.sh EXVIS FIXTURE SOURCE_DIR
set -euo pipefail
exvis=$(realpath "$1")
fixture=$(realpath "$2")
src=$(realpath "$3")
config="$src/configs/batch_dub.yaml"
work=$(mktemp -d)
batch_pid=
cleanup() {
  [[ -n $batch_pid ]] && kill -9 "$batch_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
items=120
"$fixture" "$work" --items $items --seconds 10 --distinct 6 > /dev/null
cd "$work"

# 1. Start, wait until a few items are complete, kill -9.
"$exvis" batch manifest.csv --config "$config" -j 2 --results run1.jsonl > run1.log 2>&1 &
batch_pid=$!
for _ in $(seq 1 600); do
  n=$( (find out -name '*.done.json' 2>/dev/null || true) | wc -l)
  (( n >= 8 )) && break
  sleep 0.02
done
kill -9 "$batch_pid"
wait "$batch_pid" 2>/dev/null || true
batch_pid=
before=$(find out -name '*.done.json' | wc -l)
echo "killed after $before of $items items were complete"
if (( before >= items )); then
  echo "the batch finished before it could be killed; the test proves nothing" >&2
  exit 1
fi
(( before >= 8 ))
find out -name '*.done.json' -printf '%f\n' | sed 's/\.glb\.done\.json$//' | sort > complete_before

# Every file under a final name is whole: a .glb's header length is its size, every record parses.
check_outputs() {
  python3 - "$@" <<'PY'
import json, os, struct, sys, glob, hashlib
bad = 0
for f in glob.glob("out/*.glb"):
    with open(f, "rb") as h:
        head = h.read(12)
    magic, version, length = struct.unpack("<4sII", head)
    if magic != b"glTF" or version != 2 or length != os.path.getsize(f):
        print("half-written:", f); bad += 1
for f in glob.glob("out/*.done.json"):
    rec = json.load(open(f))
    for item in rec["files"]:
        p = os.path.join(os.path.dirname(f), item["path"])
        if hashlib.sha256(open(p, "rb").read()).hexdigest() != item["sha256"]:
            print("record does not match:", f); bad += 1
sys.exit(1 if bad else 0)
PY
}
check_outputs

# 2. Rerun: exit 0, the complete items are skipped (not redone), the others done once.
"$exvis" batch manifest.csv --config "$config" -j 2 --results run2.jsonl > run2.log 2>&1
python3 - $items <<'PY'
import json, sys
items = int(sys.argv[1])
before = set(open("complete_before").read().split())
lines = [json.loads(l) for l in open("run2.jsonl")]
ids = [l["id"] for l in lines]
assert len(ids) == len(set(ids)) == items, f"{len(ids)} result lines, {len(set(ids))} ids, expected {items}"
skipped = {l["id"] for l in lines if l["status"] == "skipped"}
done = {l["id"] for l in lines if l["status"] == "done"}
assert skipped == before, f"skipped {len(skipped)}, complete before the rerun {len(before)}"
assert done | skipped == set(ids) and not (done & skipped), "every item exactly once"
print(f"rerun: {len(skipped)} skipped, {len(done)} done")
PY
check_outputs
[[ $(find out -name '*.glb' | wc -l) == "$items" ]]
[[ $(find out -name '*.done.json' | wc -l) == "$items" ]]
if find out -name '*.tmp.*' | grep -q .; then
  echo "temporary files left after the rerun:" >&2; find out -name '*.tmp.*' >&2; exit 1
fi
# The killed-and-resumed outputs are byte for byte those of a run that was never interrupted.
mkdir ref && "$fixture" ref --items $items --seconds 10 --distinct 6 > /dev/null
(cd ref && "$exvis" batch manifest.csv --config "$config" -j 2 2> log)
for f in ref/out/*.glb; do cmp "$f" "out/${f#ref/out/}"; done

# The .glb files pass the Khronos glTF validator (setup.sh test installs it beside formats/).
validator=$src/formats/tools/gltf_validator/validate.js
if [[ -f $src/formats/tools/gltf_validator/node_modules/gltf-validator/package.json ]] && command -v node > /dev/null; then
  node "$validator" out/line_00000.glb out/line_00057.glb out/line_00119.glb > validator.json
elif [[ -n ${CI:-} ]]; then
  echo "the glTF validator is not installed (setup.sh test installs it)" >&2; exit 1
else
  echo "note: glTF validator not installed; .glb files checked by header only"
fi

# 3. A third run does nothing; --force redoes everything.
"$exvis" batch manifest.csv --config "$config" --results run3.jsonl 2> run3.log
[[ $(grep -c '"status":"skipped"' run3.jsonl) == "$items" ]]
"$exvis" batch manifest.csv --config "$config" --force --shard 1/4 --results run4.jsonl 2> run4.log
[[ $(grep -c '"status":"done"' run4.jsonl) == $((items / 4)) ]]

# 4. A failing item: exit code 1, the failure in the log and the results, the rest done.
sed -i 's|^line_00003,takes/0003.npy|line_00003,takes/absent.npy|' manifest.csv
rm out/line_00003.glb out/line_00004.glb
if "$exvis" batch manifest.csv --config "$config" --results run5.jsonl 2> run5.log; then
  echo "a failed item did not make the exit code 1" >&2; exit 1
fi
grep -q 'failed line_00003: .*absent.npy' run5.log
grep -q '"id":"line_00004","line":6,"output":"out/line_00004.glb".*"status":"done"' run5.jsonl
grep -q '1 done, 118 skipped (complete), 1 failed' run5.log

# 5. JSON Lines: the same job, the same bytes.
mkdir j && "$fixture" j --items 6 --seconds 10 --distinct 6 --jsonl > /dev/null
(cd j && "$exvis" batch manifest.jsonl --config "$config" 2> log)
for i in 0 1 2 5; do cmp "j/out/line_0000$i.glb" "out/line_0000$i.glb"; done
echo "batch resume test passed"
