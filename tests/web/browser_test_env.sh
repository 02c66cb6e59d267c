# Sourced by the page tests: checks that headless Chromium and playwright-core are installed
# (./setup.sh test installs them; under CI their absence is a failure, elsewhere a skip), and
# makes a scratch folder $work (removed on exit) and the screenshot folder $shots.
#   source browser_test_env.sh SOURCE_DIR SCREENSHOT_DIR
if [[ ! -x /usr/bin/chromium || ! -d $1/web/node_modules/playwright-core ]]; then
  if [[ -n ${CI:-} ]]; then
    echo "chromium or playwright-core missing; ./setup.sh test installs them" >&2
    exit 1
  fi
  echo "SKIP: chromium or web/node_modules missing (./setup.sh test installs them)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shots=$2
mkdir -p "$shots"
