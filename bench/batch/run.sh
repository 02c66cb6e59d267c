#!/usr/bin/env bash
# Batch dubbing throughput: a manifest of ITEMS ten-second utterances of the built-in corpus
# (68 landmarks, 30 fps, 300 frames each; DISTINCT different takes, cycled), transformed by a
# happy bundle and written as morph-target .glb files (configs/batch_dub.yaml), end to end with
# `exvis batch` at 1 and 2 threads. Prints utterances per minute, the 2-thread speed-up and the
# peak resident memory of each run.
#
#   bench/batch/run.sh [BUILD_DIR] [ITEMS] [DISTINCT]      (defaults: build/release 1000 50)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$root/build/release}")
items=${2:-1000}
distinct=${3:-50}
exvis=$build/exvis
fixture=$build/exvis_batch_fixture
for f in "$exvis" "$fixture"; do
  [[ -x $f ]] || { echo "missing $f: cmake --build $build --target exvis exvis_batch_fixture" >&2; exit 1; }
done
work=$(mktemp -d "${BENCH_TMPDIR:-${TMPDIR:-/tmp}}/exvis-batch-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$fixture" "$work" --items "$items" --seconds 10 --distinct "$distinct"
cd "$work"

# Runs the batch with $1 threads; prints "seconds peak_kib cpu_seconds load_average".
measure() {
  rm -rf out ./*.jsonl
  python3 - "$exvis" "$root/configs/batch_dub.yaml" "$1" <<'PY'
import resource, subprocess, sys, time
exvis, config, jobs = sys.argv[1:4]
load = open("/proc/loadavg").read().split()[0]
start = time.monotonic()
with open("batch.log", "w") as log:
    rc = subprocess.call([exvis, "batch", "manifest.csv", "--config", config, "-j", jobs,
                          "--results", "results.jsonl"], stdout=log, stderr=log)
seconds = time.monotonic() - start
if rc != 0:
    sys.exit(f"exvis batch failed ({rc}); see batch.log")
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
print(f"{seconds:.3f} {usage.ru_maxrss} {usage.ru_utime + usage.ru_stime:.3f} {load}")
PY
  local done
  done=$(grep -c '"status":"done"' results.jsonl)
  [[ $done == "$items" ]] || { echo "only $done of $items items done" >&2; exit 1; }
}

read -r s1 m1 c1 l1 < <(measure 1)
bytes=$(du -sb out | cut -f1)
read -r s2 m2 c2 l2 < <(measure 2)
python3 - "$items" "$s1" "$m1" "$c1" "$l1" "$s2" "$m2" "$c2" "$l2" "$bytes" <<'PY'
import os, sys
items = int(sys.argv[1])
s1, m1, c1, l1, s2, m2, c2, l2, size = map(float, sys.argv[2:11])
print(f"{items} ten-second utterances (300 frames x 68 landmarks) -> .glb, {size / items / 1024:.0f} KiB each; {os.cpu_count()} cores")
for name, s, m, c, l in (("1 thread ", s1, m1, c1, l1), ("2 threads", s2, m2, c2, l2)):
    print(f"{name}: {s:7.2f} s  {items * 60 / s:6.0f} utterances/min  peak RSS {m / 1024:5.1f} MiB  "
          f"CPU {c * 1000 / items:5.1f} ms/utterance  (load average before: {l:.2f})")
print(f"speed-up 1 -> 2 threads: {s1 / s2:.2f}x")
PY
