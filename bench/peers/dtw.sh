#!/usr/bin/env bash
# Times exvis DTW side by side with the DTW implementations Debian packages, on the same inputs,
# with peak memory: mlpy's dtw_std (C, 1-D sequences only) and SPTK's dtw command (C,
# multi-dimensional). Both keep the full n x m matrix; exvis keeps 2 bits per cell.
#
# Usage: bench/peers/dtw.sh BUILD_DIR [SIZES] [REPEATS]
#   BUILD_DIR  an exvis build folder with bench/dtw_bench (e.g. build/release)
#   SIZES      comma-separated sequence lengths n (n x n grids), default 1000,2000,5000
#   REPEATS    timed runs per peer and size, best kept, default 3 (SPTK: 1 above 3000 frames)
set -euo pipefail

if [[ $# -lt 1 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
build_dir=$1
sizes=${2:-1000,2000,5000}
repeats=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
bench="$build_dir/bench/dtw_bench"
if [[ ! -x $bench ]]; then
  echo "dtw.sh: '$bench' not found; build it first: cmake --build $build_dir --target dtw_bench" >&2
  exit 1
fi

# The peers and the tools to measure them, from Debian's packages.
packages=(python3-numpy python3-mlpy sptk time libopenblas0-pthread)
if ! dpkg -s "${packages[@]}" > /dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "dtw.sh: install ${packages[*]} (apt-get install) or run as root" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}" > /dev/null
fi

work=$(mktemp -d -t exvis_dtw_peers.XXXXXX)
trap 'rm -rf "$work"' EXIT

# The Debian python (the one with numpy and mlpy); OpenBLAS tuned for the machine it runs on.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 "$here/dtw_peers.py" \
  --bench "$bench" --sptk /usr/libexec/sptk/bin/dtw --work "$work" --sizes "$sizes" \
  --repeats "$repeats"
