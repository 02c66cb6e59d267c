#!/usr/bin/env bash
# Runs every peer comparison (PCA, FastICA, DTW) against one exvis build, one after the other,
# and keeps their tables in BUILD_DIR/peers/*.txt.
#   bench/peers/all.sh [BUILD_DIR]     (default build/release; build the bench targets first)
set -euo pipefail
build_dir=${1:-build/release}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$build_dir/peers"
for peer in pca fastica dtw; do
  echo "== $peer"
  "$here/$peer.sh" "$build_dir" | tee "$build_dir/peers/$peer.txt"
done
