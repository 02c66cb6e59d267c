#!/usr/bin/env bash
# Times exvis PCA (fit and reconstruction) side by side with scikit-learn's PCA solvers and
# NumPy, on the same 5,000 x 70,110 float32 frames, with peak memory and accuracy.
#
# Usage: bench/peers/pca.sh [BUILD_DIR] [REPEATS] [SOLVERS]
#   BUILD_DIR  an exvis build folder with bench/shape_bench, default build/release
#   REPEATS    timed runs per peer, best kept, default 3 (svd_solver='full': 1)
#   SOLVERS    scikit-learn svd_solver values, default arpack,randomized,full
#              (full is LAPACK's complete SVD: about a minute and 4 GB more)
set -euo pipefail

if [[ ${1:-} == -h || ${1:-} == --help ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
build_dir=${1:-build/release}
repeats=${2:-3}
solvers=${3:-arpack,randomized,full}
here=$(cd "$(dirname "$0")" && pwd)
bench="$build_dir/bench/shape_bench"
if [[ ! -x $bench ]]; then
  echo "pca.sh: '$bench' not found; build it first: cmake --build $build_dir --target shape_bench" >&2
  exit 1
fi

# The peers, from Debian's packages: scikit-learn on NumPy with the threaded OpenBLAS.
packages=(python3-sklearn python3-numpy libopenblas0-pthread)
if ! dpkg -s "${packages[@]}" > /dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "pca.sh: install ${packages[*]} (apt-get install) or run as root" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}" > /dev/null
fi

work=$(mktemp -d -t exvis_pca_peers.XXXXXX)
trap 'rm -rf "$work"' EXIT

# The Debian python (the one with numpy and scikit-learn); OpenBLAS tuned for this machine.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$here/pca_peers.py" \
  --bench "$bench" --work "$work" --repeats "$repeats" --solvers "$solvers"
