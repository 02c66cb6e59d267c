#!/usr/bin/python3
"""Times exvis DTW and Debian's DTW peers on the same inputs and prints a table with ratios.

Run through bench/peers/dtw.sh, which installs the peers. Inputs are 5-dim (and 1-dim, for mlpy)
Gaussian random walks, n x n, rounded to float32 so that SPTK (which reads floats) and exvis
(which reads the same values as doubles from .npy) see identical numbers.

Peers:
  mlpy.dtw_std      C, 1-D only, squared local cost, returns the full n x m cost matrix.
  SPTK dtw -p 2     C, multi-dimensional, steps (1,0) (1,1) (0,1) weighted 1 2 1, Euclidean
                    (not squared) local cost, a 32-byte struct per cell of the n x m grid.
exvis runs the same step pattern (diagonal weight 2 against SPTK) with its squared local cost.
Times are the best of REPEATS runs; memory is the peak resident set of the whole process
(/usr/bin/time), with each program's start-up floor listed separately.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

SEED = 20240611


def make_inputs(work, sizes):
    rng = np.random.default_rng(SEED)
    cases = {}
    for n in sizes + [2]:
        for d in (1, 5):
            name = f"walk{d}d_{n}"
            a = np.cumsum(rng.standard_normal((n, d)), axis=0).astype(np.float32)
            b = np.cumsum(rng.standard_normal((n, d)), axis=0).astype(np.float32)
            np.save(os.path.join(work, name + "_a.npy"), a.astype(np.float64))
            np.save(os.path.join(work, name + "_b.npy"), b.astype(np.float64))
            a.tofile(os.path.join(work, name + "_a.f32"))
            b.tofile(os.path.join(work, name + "_b.f32"))
            cases[(n, d)] = name
    return cases


def timed(command, env=None):
    """Runs command under /usr/bin/time; returns (wall s, cpu s, peak RSS MiB, stdout)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as report:
        # CPU time from the kernel's accounting of waited-for children (microseconds), which
        # is finer than /usr/bin/time's 10 ms.
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        out = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", report.name] + command,
                             env=env, check=True, stdout=subprocess.PIPE,
                             stderr=subprocess.DEVNULL).stdout
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        rss_kb = report.read().split()[-1]
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, int(rss_kb) / 1024.0, out


def run_exvis(bench, work, case, repeats, diagonal_weight=1.0):
    env = dict(os.environ, EXVIS_BENCH_DTW_DIR=work, EXVIS_BENCH_DTW_CASE=case,
               EXVIS_BENCH_DTW_DIAGONAL_WEIGHT=str(diagonal_weight))
    _, _, rss, out = timed([bench, "--benchmark_filter=^BM_DtwFromFiles$",
                            "--benchmark_format=json",
                            f"--benchmark_repetitions={repeats}"], env)
    runs = [r for r in json.loads(out)["benchmarks"] if r.get("run_type") == "iteration"]
    if not runs or "error_message" in runs[0]:
        sys.exit(f"dtw_peers: dtw_bench failed on {case}: {runs[0].get('error_message', '?')}")
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[runs[0]["time_unit"]]
    return {"wall": min(r["real_time"] for r in runs) * scale,
            "cpu": min(r["cpu_time"] for r in runs) * scale, "rss": rss,
            "cost": runs[0]["cost"], "path": int(runs[0]["path"])}


def mlpy_child(a_path, b_path, repeats):
    """In a child process: loads a 1-D pair and times mlpy.dtw_std on it."""
    import mlpy  # pylint: disable=import-outside-toplevel
    x = np.ascontiguousarray(np.load(a_path)[:, 0])
    y = np.ascontiguousarray(np.load(b_path)[:, 0])
    best = {"wall": float("inf"), "cpu": float("inf"), "cost": 0.0, "path": 0}
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        dist, _, path = mlpy.dtw_std(x, y, dist_only=False, squared=True)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        best = {"wall": min(best["wall"], wall), "cpu": min(best["cpu"], cpu),
                "cost": float(dist), "path": len(path[0])}
    print(json.dumps(best))


def run_mlpy(work, case, repeats):
    prefix = os.path.join(work, case)
    _, _, rss, out = timed([sys.executable, __file__, "--mlpy-child", prefix + "_a.npy",
                            prefix + "_b.npy", str(repeats)])
    result = json.loads(out)
    result["rss"] = rss
    return result


def run_sptk(sptk, work, case, dim, repeats):
    prefix = os.path.join(work, case)
    best = {"wall": float("inf"), "cpu": float("inf"), "rss": 0.0}
    for _ in range(repeats):
        # "dtw reference test": rows of the test sequence index the first axis, as a in exvis.
        wall, cpu, rss, _ = timed([sptk, "-l", str(dim), "-p", "2", "-s", prefix + ".score",
                                   "-v", prefix + ".path", prefix + "_b.f32", prefix + "_a.f32"])
        best = {"wall": min(best["wall"], wall), "cpu": min(best["cpu"], cpu),
                "rss": max(best["rss"], rss)}
    return best


def ms(seconds):
    return f"{seconds * 1e3:.1f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", required=True)
    parser.add_argument("--sptk", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--sizes", default="1000,2000,5000")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    cases = make_inputs(args.work, sizes)

    floor_exvis = run_exvis(args.bench, args.work, cases[(2, 5)], 1)["rss"]
    floor_mlpy = run_mlpy(args.work, cases[(2, 1)], 1)["rss"]
    floor_sptk = run_sptk(args.sptk, args.work, cases[(2, 5)], 5, 1)["rss"]

    rows = []
    plain = []
    for n in sizes:
        plain.append((n, run_exvis(args.bench, args.work, cases[(n, 5)], args.repeats)))
        exvis_1d = run_exvis(args.bench, args.work, cases[(n, 1)], args.repeats)
        mlpy = run_mlpy(args.work, cases[(n, 1)], args.repeats)
        same = abs(mlpy["cost"] - exvis_1d["cost"]) <= 1e-9 * abs(mlpy["cost"])
        check = (f"cost {'equal' if same else 'DIFFERS'} ({mlpy['cost']:.6g}), path "
                 f"{mlpy['path']} vs {exvis_1d['path']}")
        rows.append((f"{n} x {n}, 1-D", "mlpy.dtw_std", mlpy, exvis_1d, check))

        exvis_sptk = run_exvis(args.bench, args.work, cases[(n, 5)], args.repeats, 2.0)
        sptk = run_sptk(args.sptk, args.work, cases[(n, 5)], 5, 1 if n > 3000 else args.repeats)
        rows.append((f"{n} x {n}, 5-D", "SPTK dtw -p 2", sptk, exvis_sptk,
                     "steps 1 2 1 both; SPTK local cost Euclidean"))

    print("| grid | peer | peer wall ms | peer cpu ms | peer RSS MiB | exvis wall ms | "
          "exvis cpu ms | exvis RSS MiB | wall ratio | cpu ratio | RSS ratio | check |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for grid, peer, p, e, check in rows:
        print(f"| {grid} | {peer} | {ms(p['wall'])} | {ms(p['cpu'])} | {p['rss']:.1f} | "
              f"{ms(e['wall'])} | {ms(e['cpu'])} | {e['rss']:.1f} | {p['wall'] / e['wall']:.1f}x | "
              f"{p['cpu'] / e['cpu']:.1f}x | {p['rss'] / e['rss']:.1f}x | {check} |")
    print()
    print("exvis alone, 5-D, unit weights (the issue's C peer, dtaidistance, which Debian does "
          "not package: 618 ms and 194 MB at 5000 x 5000):")
    for n, e in plain:
        print(f"  {n} x {n}: wall {ms(e['wall'])} ms, cpu {ms(e['cpu'])} ms, peak RSS "
              f"{e['rss']:.1f} MiB, cost {e['cost']:.6g}, path {e['path']}")
    print()
    print(f"start-up floor (2 x 2 input), peak RSS MiB: exvis dtw_bench {floor_exvis:.1f}, "
          f"python + mlpy {floor_mlpy:.1f}, SPTK dtw {floor_sptk:.1f}")
    print(f"timing: best of {args.repeats} (SPTK once above 3000 frames); exvis times are "
          "Google Benchmark's per-call real and cpu time, peers' include their own set-up only "
          "(mlpy: the dtw_std call; SPTK: the whole command, reading ~KB of input).")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--mlpy-child":
        mlpy_child(sys.argv[2], sys.argv[3], int(sys.argv[4]))
    else:
        main()
