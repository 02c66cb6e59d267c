#!/usr/bin/env bash
# Times exvis FastICA side by side with scikit-learn's FastICA and R's fastICA (methods "C" and
# "R") on the same N x 20 mixtures: parallel (symmetric) algorithm, logcosh contrast, the same
# tol and max_iter, unit-variance whitening. Prints each time, the iterations taken, the ratio
# to exvis and the Amari index between each peer's unmixing matrix and exvis's (0 = the same
# sources up to order and scale).
#
# Usage: bench/peers/fastica.sh BUILD_DIR [SIZES] [REPEATS]
#   BUILD_DIR  an exvis build folder with bench/fastica_bench (e.g. build/release)
#   SIZES      comma-separated sample counts N, default 10000,100000
#   REPEATS    timed runs per implementation and size, best kept, default 5
set -euo pipefail

if [[ $# -lt 1 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
build_dir=$1
sizes=${2:-10000,100000}
repeats=${3:-5}
here=$(cd "$(dirname "$0")" && pwd)
bench="$build_dir/bench/fastica_bench"
if [[ ! -x $bench ]]; then
  echo "fastica.sh: '$bench' not found; build it first: cmake --build $build_dir --target fastica_bench" >&2
  exit 1
fi

# The peers, from Debian's packages; OpenBLAS (threaded) under numpy and R.
packages=(python3-sklearn r-cran-fastica libopenblas0-pthread)
if ! dpkg -s "${packages[@]}" > /dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "fastica.sh: install ${packages[*]} (apt-get install) or run as root" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}" > /dev/null
fi

work=$(mktemp -d -t exvis_fastica_peers.XXXXXX)
trap 'rm -rf "$work"' EXIT

# The Debian python (the one with numpy and scikit-learn); OpenBLAS tuned for the machine it
# runs on, for the peers and exvis alike.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$here/fastica_peers.py" \
  --bench "$bench" --rscript "$here/fastica_peer.R" --work "$work" --sizes "$sizes" \
  --repeats "$repeats"
