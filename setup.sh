#!/usr/bin/env bash
# exvis set-up: installs the Debian packages exvis needs (when missing), builds, and runs.
#
#   ./setup.sh            install, build (build/release) and run the demo on built-in data
#   ./setup.sh test       install, build and run the whole test suite: the release build with
#                         warnings as errors (build/ci), then again under ASan + UBSan (build/asan)
#   ./setup.sh build      install and build build/release only
#   ./setup.sh deps       install the packages only
set -euo pipefail
cd "$(dirname "$0")"

# Build and test dependencies, by Debian 12 package name.
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libboost-graph-dev libyaml-cpp-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libcli11-dev libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "exvis setup: installing ${missing[*]}"
    local sudo=""
    [[ $(id -u) -eq 0 ]] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# The Khronos glTF validator (npm gltf-validator), installed beside the project for the tests.
install_validator() {
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    packages+=(nodejs npm)
    install_missing
  fi
  local dir=formats/tools/gltf_validator
  if [[ ! -f $dir/node_modules/gltf-validator/package.json ]]; then
    echo "exvis setup: installing the Khronos glTF validator (npm) in $dir"
    npm install --prefix "$dir" --no-package-lock --no-audit --no-fund --loglevel=error
  fi
}

jobs=$(nproc 2>/dev/null || echo 2)

build() {  # build PRESET
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$jobs"
}

run_tests() {  # run_tests PRESET
  build "$1"
  ctest --preset "$1" -j "$jobs"
}

case "${1:-demo}" in
  deps) install_missing ;;
  build) install_missing; build release ;;
  demo)
    install_missing
    build release
    ./build/release/exvis demo
    ;;
  test)
    install_missing
    install_validator
    run_tests ci
    run_tests asan
    ;;
  *)
    echo "usage: ./setup.sh [demo|test|build|deps]" >&2
    exit 2
    ;;
esac
