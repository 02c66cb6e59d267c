#!/usr/bin/env bash
# exvis set-up: installs the Debian packages exvis needs (when missing), builds, and runs.
#
#   ./setup.sh            install, build (build/release) and run the demo on built-in data
#   ./setup.sh test       install, build and run the whole test suite: the release build with
#                         warnings as errors (build/ci), then again under ASan + UBSan (build/asan)
#   ./setup.sh build      install and build build/release only
#   ./setup.sh deps       install the packages only
#   ./setup.sh web        install the page libraries (three.js, Chart.js) into web/node_modules
set -euo pipefail
cd "$(dirname "$0")"

# Build and test dependencies, by Debian 12 package name.
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates ccache
  libeigen3-dev libboost-graph-dev libyaml-cpp-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libcli11-dev libtbb-dev libgtest-dev libgmock-dev libbenchmark-dev
  libespeak-ng-dev espeak-ng-data
  python3-numpy
  slurm-wlm munge
)
# Only for the tests: the browser the page tests drive.
test_packages=(chromium)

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

# npm packages beside the project: the page libraries exvis inlines into its HTML pages and the
# headless-browser driver (web/package.json), and the Khronos glTF validator for the tests.
npm_install() {  # npm_install DIR CHECK_FILE...
  local dir=$1 missing=0
  shift
  if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    packages+=(nodejs npm)  # Debian's; a node that came with npm (e.g. NodeSource) is kept
    install_missing
  fi
  for f in "$@"; do [[ -f $dir/node_modules/$f ]] || missing=1; done
  if ((missing)); then
    echo "exvis setup: npm install in $dir"
    npm install --prefix "$dir" --no-package-lock --no-audit --no-fund --loglevel=error
  fi
}
install_web() {
  npm_install web three/package.json chart.js/package.json playwright-core/package.json
}
install_validator() {
  npm_install formats/tools/gltf_validator gltf-validator/package.json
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
  web) install_missing; install_web ;;
  build) install_missing; install_web; build release ;;
  demo)
    install_missing
    install_web
    build release
    ./build/release/exvis demo
    ;;
  test)
    packages+=("${test_packages[@]}")
    install_missing
    install_web
    install_validator
    run_tests ci
    run_tests asan
    ;;
  *)
    echo "usage: ./setup.sh [demo|test|build|deps|web]" >&2
    exit 2
    ;;
esac
