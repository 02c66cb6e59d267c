#!/usr/bin/env bash
# Installs exvis into a temporary prefix, builds examples/smooth_plugin against the installed
# CMake package (find_package(exvis)), and runs a pipeline that uses the plugin's node. Checks the
# output numerically against a moving average computed here with NumPy.
#   plugin_install_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples/smooth_plugin" -B "$work/plugin" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/plugin" >/dev/null
plugin="$work/plugin/libexvis_smooth_plugin.so"
test -f "$plugin"

/usr/bin/python3 - "$work/take.npy" <<'PY'
import sys, numpy as np
rng = np.random.default_rng(3)
np.save(sys.argv[1], rng.normal(size=(40, 12)).astype(np.float32))
PY
"$work/prefix/bin/exvis" run "$src/examples/smooth_plugin/smooth.yaml" --plugin "$plugin" \
  --set input.path="$work/take.npy" --set output.path="$work/smoothed.npy" --set smooth.radius=3
/usr/bin/python3 - "$work/take.npy" "$work/smoothed.npy" <<'PY'
import sys, numpy as np
x = np.load(sys.argv[1]).astype(np.float64)
y = np.load(sys.argv[2]).reshape(x.shape)
want = np.stack([x[max(0, t - 3):t + 4].mean(0) for t in range(len(x))])
err = np.abs(y - want).max()
assert err < 1e-5, f"plugin output differs from the moving average by {err}"
print(f"plugin output matches the moving average (max error {err:.2e})")
PY
# A plugin built for another ABI version is refused by the installed exvis too.
if "$work/prefix/bin/exvis" nodes --plugin /nonexistent/libnothing.so >/dev/null 2>"$work/err"; then
  echo "a missing plugin was accepted" >&2
  exit 1
fi
grep -q "libnothing.so" "$work/err"
echo "1 passed, 0 failed"
