#!/usr/bin/env bash
# exvis batch as a Slurm job array on a single-node cluster that this script sets up for
# localhost in a temporary folder: munged, slurmctld and slurmd with their own sockets, ports,
# state and logs (nothing under /etc or /var is touched), `sbatch --array=0-3`, then checks that
# every manifest item was done exactly once across the four shards, and stops the daemons.
# It installs nothing: setup.sh installs slurm-wlm and munge.
#   slurm_array_test.sh EXVIS FIXTURE SOURCE_DIR        (exit 77 = skipped: Slurm not installed)
set -euo pipefail
exvis=$(realpath "$1")
fixture=$(realpath "$2")
src=$(realpath "$3")
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
  if ! command -v "$tool" > /dev/null 2>&1 && [[ ! -x /usr/sbin/$tool ]]; then
    if [[ -n ${CI:-} ]]; then
      echo "$tool not found: setup.sh installs slurm-wlm and munge" >&2
      exit 1
    fi
    echo "skipped: $tool not found (apt-get install slurm-wlm munge)"
    exit 77
  fi
done
export PATH=$PATH:/usr/sbin
if [[ $(id -u) -ne 0 ]]; then
  [[ -n ${CI:-} ]] && { echo "the Slurm test runs the daemons as root" >&2; exit 1; }
  echo "skipped: the daemons of this test run as root"
  exit 77
fi

t=$(mktemp -d /tmp/exvis-slurm.XXXXXX)
chmod 700 "$t"
pids=()
stop_daemons() {
  local pid
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  pids=()
}
show_logs() {
  local f
  for f in "$t"/log/* "$t"/job/slurm-*.out; do
    if [[ -f $f ]]; then echo "== $f"; tail -n 30 "$f"; fi
  done >&2
  return 0
}
on_exit() {
  local rc=$?
  set +e
  (( rc != 0 )) && show_logs
  stop_daemons
  rm -rf "$t"
  exit $rc
}
trap on_exit EXIT

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1; shift
  local end=$((SECONDS + seconds))
  until "$@"; do
    (( SECONDS < end )) || { echo "timed out after ${seconds} s waiting for: $*" >&2; return 1; }
    sleep 0.5
  done
}

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

mkdir -p "$t"/{munge,state,spool,log,job}
chmod 700 "$t/munge"

# munge: a fresh key and a private socket.
mungekey --create --keyfile "$t/munge/munge.key" --force
chmod 600 "$t/munge/munge.key"
munged --foreground --force --key-file "$t/munge/munge.key" --socket "$t/munge/socket" \
  --pid-file "$t/munge/munged.pid" --log-file "$t/log/munged.log" --seed-file "$t/munge/seed" \
  > "$t/log/munged.out" 2>&1 &
pids+=($!)
wait_for 20 test -S "$t/munge/socket"
munge --socket "$t/munge/socket" -n > /dev/null

host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF=$t/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=exvistest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge/socket
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/log/slurmctld.log
SlurmdLogFile=$t/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
NodeName=exvisnode NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=batch Nodes=exvisnode Default=YES MaxTime=INFINITE State=UP
CONF
# Processes are tracked by parent id (proctrack/linuxproc) and tasks are not confined
# (task/none); slurmd only reads the machine's cgroup layout, it creates no cgroup.

slurmctld -D -c -f "$SLURM_CONF" > "$t/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N exvisnode -f "$SLURM_CONF" > "$t/log/slurmd.out" 2>&1 &
pids+=($!)
node_idle() { [[ $(sinfo -h -N -n exvisnode -o %t 2> /dev/null) == idle ]]; }
wait_for 90 node_idle

# The job: 22 items of 10 s from the built-in corpus, one of them bad.
"$fixture" "$t/job" --items 22 --seconds 10 --distinct 4 --bad 1 > /dev/null
job=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --chdir "$t/job" \
  --output "$t/job/slurm-%A_%a.out" \
  --wrap "'$exvis' batch manifest.csv --config '$src/configs/batch_dub.yaml' -j 1 --results results.jsonl")
echo "submitted job array $job"
array_gone() { [[ -z $(squeue -h -j "$job" -o %i 2> /dev/null) ]]; }
wait_for 300 array_gone

python3 - "$t/job" <<'PY'
import collections, glob, json, os, sys
job = sys.argv[1]
lines = [json.loads(l) for l in open(os.path.join(job, "results.jsonl"))]
ids = [l.strip().split(",")[0] for l in open(os.path.join(job, "manifest.csv")).readlines()[1:]]
by_id = collections.Counter(l["id"] for l in lines)
assert set(by_id) == set(ids), f"results for {len(by_id)} of {len(ids)} items"
assert all(n == 1 for n in by_id.values()), "an item ran twice: " + str([i for i, n in by_id.items() if n > 1])
shards = collections.Counter(l["shard"] for l in lines)
assert sorted(shards) == ["0/4", "1/4", "2/4", "3/4"], shards
for i, item in enumerate(ids):   # item i belongs to shard i mod 4
    line = next(l for l in lines if l["id"] == item)
    assert line["shard"] == f"{i % 4}/4", (item, line["shard"])
failed = [l["id"] for l in lines if l["status"] == "failed"]
assert failed == [ids[-1]], failed
done = [l for l in lines if l["status"] == "done"]
assert len(done) == len(ids) - 1
for l in done:
    out = os.path.join(job, l["output"])
    assert os.path.getsize(out) > 0 and os.path.exists(out + ".done.json"), out
logs = glob.glob(os.path.join(job, "slurm-*.out"))
assert len(logs) == 4, logs
assert all("from SLURM_ARRAY_TASK_ID" in open(f).read() for f in logs)
print(f"{len(done)} items done once each over shards {dict(shards)}; 1 bad item failed in its shard")
PY
# The task holding the bad item exited 1, the other three 0.
codes=$(scontrol show job "$job" 2> /dev/null | grep -o 'ExitCode=[0-9]*:[0-9]*' | sort | uniq -c | tr -s ' ')
echo "task exit codes:$codes"
[[ $codes == *"3 ExitCode=0:0"* && $codes == *"1 ExitCode=1:0"* ]]
echo "slurm array test passed"
