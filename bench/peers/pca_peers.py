#!/usr/bin/python3
"""Times exvis PCA and reconstruction against scikit-learn and NumPy on the same frames.

Run through bench/peers/pca.sh, which installs the peers. The frames (T x 3n float32, default
5,000 x 70,110 = 23,370 vertices) are written once to a .npy that both sides read: a mean face
N(0, 10^2), 24 modes with amplitudes 9 * 0.8^j, N(0, 1) coefficients, N(0, 0.05^2) noise (low
rank + noise like the scikit-learn oracle in the shared data, with a face-like decaying
spectrum).

Peers, each in its own process so that its peak memory is its own:
  sklearn PCA(n_components=10, svd_solver=...) for 'arpack', 'randomized' (its defaults:
  n_oversamples=10, n_iter='auto' = 7 power iterations) and 'full' (LAPACK gesdd, optional).
  NumPy reconstruction mean + b @ P, fresh output each call and into a reused buffer.
Times are the best of REPEATS runs (exvis: of the repetitions of BM_PcaFit in shape_bench); the
first fit in a process also pays the first touch of the frames' pages, which on virtual
machines costs more than the fit itself. Peak memory is the peak resident set during the fit
above the resident set before it (Linux VmHWM after a reset through /proc/self/clear_refs).
Accuracy: each fit's components against those of the first solver listed (default arpack:
ARPACK to machine precision, tol=0) as the largest 1 - |cos| over the components, and its
explained variances relative to that solver's.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

SEED = 2024
COMPONENTS = 10


def make_frames(path, frames, dims):
    rng = np.random.default_rng(SEED)
    mean = 10.0 * rng.standard_normal(dims)
    modes = rng.standard_normal((24, dims)) * (9.0 * 0.8 ** np.arange(24))[:, None]
    x = np.lib.format.open_memmap(path, mode="w+", dtype=np.float32, shape=(frames, dims))
    for t0 in range(0, frames, 250):
        t1 = min(frames, t0 + 250)
        coef = rng.standard_normal((t1 - t0, 24))
        x[t0:t1] = mean + coef @ modes + 0.05 * rng.standard_normal((t1 - t0, dims))
    x.flush()
    del x


def vm_kib(field):
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def reset_peak():
    with open("/proc/self/clear_refs", "w") as clear:
        clear.write("5")


def fit_one(args):
    """Child process: one solver, REPEATS fits; prints a JSON line."""
    from sklearn.decomposition import PCA

    x = np.load(args.input)
    best = float("inf")
    extra = 0
    pca = None
    for _ in range(args.repeats):
        pca = None
        reset_peak()
        before = vm_kib("VmRSS")
        start = time.perf_counter()
        pca = PCA(n_components=COMPONENTS, svd_solver=args.solver, random_state=0).fit(x)
        best = min(best, time.perf_counter() - start)
        extra = max(extra, vm_kib("VmHWM") - before)
    np.save(os.path.join(args.work, f"sk_{args.solver}_components.npy"), pca.components_)
    np.save(os.path.join(args.work, f"sk_{args.solver}_ev.npy"), pca.explained_variance_)
    print(json.dumps({"solver": args.solver, "seconds": best, "extra_mib": extra / 1024.0,
                      "data_mib": x.nbytes / 2.0**20}))


def time_numpy_reconstruction(work, reference, repeats):
    comps = np.load(os.path.join(work, f"sk_{reference}_components.npy")).astype(np.float32)
    rng = np.random.default_rng(3)
    mean = rng.standard_normal(comps.shape[1]).astype(np.float32)
    frames = 5000
    b = rng.standard_normal((frames, comps.shape[0])).astype(np.float32)
    results = {}
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        out = mean + b @ comps
        best = min(best, time.perf_counter() - start)
        del out
    results["fresh"] = frames / best
    for block in (16, frames):
        out = np.zeros((block, comps.shape[1]), dtype=np.float32)
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            for f0 in range(0, frames - block + 1, block):
                np.matmul(b[f0:f0 + block], comps, out=out)
                out += mean
            best = min(best, time.perf_counter() - start)
        results[f"reused_{block}"] = (frames // block * block) / best
    return results


def run_exvis(bench, input_path, work):
    out_dir = os.path.join(work, "exvis")
    os.makedirs(out_dir, exist_ok=True)
    json_path = os.path.join(work, "exvis.json")
    env = dict(os.environ, EXVIS_BENCH_PCA_INPUT=input_path, EXVIS_BENCH_PCA_OUTPUT=out_dir)
    subprocess.run([bench, "--benchmark_filter=BM_PcaFit|BM_Reconstruct/|BM_WriteBandwidth",
                    "--benchmark_format=console", f"--benchmark_out={json_path}",
                    "--benchmark_out_format=json"], env=env, check=True,
                   stdout=sys.stderr)
    with open(json_path) as f:
        entries = json.load(f)["benchmarks"]
    runs = {r["name"]: r for r in entries if r.get("run_type") != "iteration" or
            not r["name"].startswith("BM_PcaFit")}
    # The fit: best of its repetitions, like the peers; its peak memory: the largest.
    fits = [r for r in entries if r["name"].startswith("BM_PcaFit") and
            r.get("run_type") == "iteration"]
    best = min(fits, key=lambda r: r["real_time"])
    runs["BM_PcaFit"] = dict(best, extra_MB=max(r["extra_MB"] for r in fits),
                             repetitions=len(fits))
    return runs, out_dir


def accuracy(components, ev, ref_components, ref_ev):
    cos = np.abs(np.sum(components * ref_components, axis=1)) / (
        np.linalg.norm(components, axis=1) * np.linalg.norm(ref_components, axis=1))
    return float(max(0.0, np.max(1.0 - cos))), float(np.max(np.abs(ev / ref_ev - 1.0)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--frames", type=int, default=5000)
    parser.add_argument("--dims", type=int, default=70110)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--solvers", default="arpack,randomized,full")
    parser.add_argument("--fit-one", dest="solver")
    parser.add_argument("--input")
    args = parser.parse_args()
    if args.solver:
        fit_one(args)
        return

    input_path = os.path.join(args.work, "frames.npy")
    start = time.perf_counter()
    make_frames(input_path, args.frames, args.dims)
    print(f"frames {args.frames} x {args.dims} float32 written in "
          f"{time.perf_counter() - start:.1f} s", file=sys.stderr)

    peers = []
    for solver in args.solvers.split(","):
        repeats = 1 if solver == "full" else args.repeats
        print(f"sklearn {solver} ...", file=sys.stderr)
        done = subprocess.run([sys.executable, __file__, "--fit-one", solver, "--input",
                               input_path, "--work", args.work, "--repeats", str(repeats),
                               "--bench", args.bench], check=True, capture_output=True,
                              text=True)
        peers.append(json.loads(done.stdout.strip().splitlines()[-1]))
    reference = peers[0]["solver"]
    numpy_rates = time_numpy_reconstruction(args.work, reference, args.repeats)

    print("exvis ...", file=sys.stderr)
    runs, out_dir = run_exvis(args.bench, input_path, args.work)
    fit = runs["BM_PcaFit"]
    exvis_seconds = fit["real_time"] / 1e3
    data_mib = peers[0]["data_mib"]

    ref_c = np.load(os.path.join(args.work, f"sk_{reference}_components.npy"))
    ref_ev = np.load(os.path.join(args.work, f"sk_{reference}_ev.npy"))
    rows = []
    for p in peers:
        c = np.load(os.path.join(args.work, f"sk_{p['solver']}_components.npy"))
        ev = np.load(os.path.join(args.work, f"sk_{p['solver']}_ev.npy"))
        rows.append((f"sklearn {p['solver']}", p["seconds"], p["extra_mib"]) +
                    accuracy(c, ev, ref_c, ref_ev))
    c = np.load(os.path.join(out_dir, "components.npy"))
    ev = np.load(os.path.join(out_dir, "explained_variance.npy")).ravel()
    rows.append(("exvis", exvis_seconds, fit["extra_MB"]) + accuracy(c, ev, ref_c, ref_ev))

    fastest_peer = min(p["seconds"] for p in peers)
    print(f"\nPCA fit, {args.frames} x {args.dims} float32 ({data_mib:.0f} MiB), "
          f"{COMPONENTS} components, best of {args.repeats} (exvis: of {fit['repetitions']})")
    print(f"{'':22s}{'time s':>9s}{'x exvis':>9s}{'extra MiB':>11s}{'peak/data':>11s}"
          f"{'1-|cos| vs ' + reference:>19s}{'ev rel vs ' + reference:>18s}")
    for name, seconds, extra, cos_err, ev_err in rows:
        print(f"{name:22s}{seconds:9.3f}{seconds / exvis_seconds:9.1f}{extra:11.0f}"
              f"{(data_mib + extra) / data_mib:11.2f}{cos_err:19.1e}{ev_err:18.1e}")
    print(f"fastest scikit-learn solver / exvis: {fastest_peer / exvis_seconds:.1f}x; exvis "
          f"passes {fit['passes']:.0f}, block {fit['block']:.0f}, residual {fit['residual']:.1e}")

    print(f"\nReconstruction mean + P b, P {args.dims} x {COMPONENTS}, 5000 frames, frames/s")
    print(f"{'':40s}{'frames/s':>12s}")
    print(f"{'numpy, fresh output':40s}{numpy_rates['fresh']:12.0f}")
    print(f"{'numpy, reused 16-frame buffer':40s}{numpy_rates['reused_16']:12.0f}")
    print(f"{'numpy, reused 5000-frame buffer':40s}{numpy_rates['reused_5000']:12.0f}")
    for block in (8, 16, 5000):
        rate = runs[f"BM_Reconstruct/{block}/real_time"]["frames/s"]
        bound = runs[f"BM_WriteBandwidth/{block}/real_time"]["frames/s"]
        print(f"{f'exvis, reused {block}-frame buffer':40s}{rate:12.0f}"
              f"   (memset of that buffer: {bound:.0f})")


if __name__ == "__main__":
    main()
