"""Times exvis FastICA against scikit-learn and R fastICA on the same N x 20 mixtures.

Run by bench/peers/fastica.sh (which installs the peers); see its header for the usage.
Every implementation gets the same .npy / raw float64 input, the same contrast (logcosh,
alpha = 1), the parallel (symmetric) algorithm, tol and max_iter, unit-variance whitening where
it is an option. Agreement is the Amari index of W_exvis pinv(W_peer), which is 0 when both find
the same sources up to order and scale.
"""
import argparse
import json
import os
import subprocess
import sys
import time
import warnings

import numpy as np

DIMENSIONS = 20
# scikit-learn's defaults, which are also exvis's FastIcaOptions defaults used by BM_FastIca.
TOL = 1e-4
MAX_ITER = 200
# An Amari index above this between two fits means they found different sources.
AGREEMENT_LIMIT = 1e-2


def mixture(n, seed=2024):
    """N x 20 observations of 20 unit-variance sources (7 Laplace, 7 uniform, 6 centred
    exponential) mixed by a N(0, 1) matrix, plus an offset."""
    rng = np.random.default_rng(seed)
    s = np.concatenate([rng.laplace(size=(n, 7)), rng.uniform(-1, 1, size=(n, 7)),
                        rng.exponential(size=(n, 6)) - 1.0], axis=1)
    s = (s - s.mean(0)) / s.std(0)
    a = rng.normal(size=(DIMENSIONS, DIMENSIONS))
    return s @ a.T + np.linspace(-5.0, 5.0, DIMENSIONS)


def amari(p):
    """Amari index of a square matrix, normalised to [0, 1] (as exvis::ica::amari_index)."""
    a = np.abs(p)
    k = a.shape[0]
    rows = (a.sum(1) / a.max(1) - 1).sum()
    cols = (a.sum(0) / a.max(0) - 1).sum()
    return (rows + cols) / (2 * k * (k - 1))


def time_sklearn(x, tol, max_iter, repeats):
    from sklearn.decomposition import FastICA
    times, model = [], None
    for _ in range(repeats):
        model = FastICA(n_components=x.shape[1], algorithm='parallel', whiten='unit-variance',
                        whiten_solver='eigh', fun='logcosh', tol=tol, max_iter=max_iter,
                        random_state=0)
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')
            start = time.perf_counter()
            model.fit(x)
            times.append(time.perf_counter() - start)
    return min(times), model.n_iter_, model.components_


def time_r(script, raw, n, method, tol, max_iter, repeats, work):
    out = os.path.join(work, f'r_{method}_W_{n}.bin')
    result = subprocess.run(['Rscript', '--vanilla', script, raw, str(n), str(DIMENSIONS), method,
                             str(tol), str(max_iter), str(repeats), out],
                            check=True, capture_output=True, text=True)
    fields = dict(line.split('=', 1) for line in result.stdout.split() if '=' in line)
    w = np.fromfile(out, dtype='<f8').reshape(DIMENSIONS, DIMENSIONS)
    return float(fields['seconds']), int(fields['iterations']), w


def time_exvis(bench, work, n, repeats):
    env = dict(os.environ, EXVIS_BENCH_ICA_DIR=work)
    result = subprocess.run([bench, f'--benchmark_filter=^BM_FastIca/{n}/',
                             f'--benchmark_repetitions={repeats}', '--benchmark_format=json'],
                            check=True, capture_output=True, text=True, env=env)
    runs = [b for b in json.loads(result.stdout)['benchmarks'] if b.get('run_type') == 'iteration']
    if not runs or 'error_message' in runs[0]:
        sys.exit(f'fastica_peers.py: exvis benchmark failed: {runs[:1]}')
    seconds = min(b['real_time'] for b in runs) / 1e3  # reported in ms
    w = np.load(os.path.join(work, f'exvis_W_{n}.npy'))
    return seconds, int(runs[0]['ica_iterations']), w


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--bench', required=True)
    parser.add_argument('--rscript', required=True)
    parser.add_argument('--work', required=True)
    parser.add_argument('--sizes', default='10000,100000')
    parser.add_argument('--repeats', type=int, default=5)
    args = parser.parse_args()

    rows = []
    for n in (int(v) for v in args.sizes.split(',')):
        x = mixture(n)
        np.save(os.path.join(args.work, f'ica_X_{n}.npy'), x)
        raw = os.path.join(args.work, f'ica_X_{n}.bin')
        x.astype('<f8').tofile(raw)  # row-major N x 20, for R

        ex_s, ex_it, ex_w = time_exvis(args.bench, args.work, n, args.repeats)
        peers = [('scikit-learn', *time_sklearn(x, TOL, MAX_ITER, args.repeats))]
        for method in ('C', 'R'):
            peers.append((f'R fastICA "{method}"',
                          *time_r(args.rscript, raw, n, method, TOL, MAX_ITER, args.repeats,
                                  args.work)))
        rows.append((n, 'exvis', ex_s, ex_it, 0.0))
        for name, seconds, iterations, w in peers:
            rows.append((n, name, seconds, iterations, amari(ex_w @ np.linalg.pinv(w))))
        fastest = min(p[1] for p in peers)
        rows.append((n, 'fastest peer / exvis', fastest / ex_s, None, None))

    print(f'FastICA, parallel, logcosh, N x {DIMENSIONS}, tol {TOL:g}, max_iter {MAX_ITER}; '
          f'best of {args.repeats} runs (wall clock)')
    print(f'{"N":>7}  {"implementation":<22} {"time":>10} {"iter":>5} {"ratio":>7} '
          f'{"Amari vs exvis":>15}')
    exvis_time = {}
    for n, name, value, iterations, agreement in rows:
        if name == 'exvis':
            exvis_time[n] = value
        if iterations is None:
            print(f'{n:>7}  {name:<22} {"":>10} {"":>5} {value:>6.1f}x')
            continue
        note = '  <- other sources' if agreement > AGREEMENT_LIMIT else ''
        print(f'{n:>7}  {name:<22} {value * 1e3:>8.1f}ms {iterations:>5} '
              f'{value / exvis_time[n]:>6.1f}x {agreement:>15.2e}{note}')


if __name__ == '__main__':
    main()
