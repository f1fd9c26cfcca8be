#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ctest plugin.install: the plug-in workflow of examples/joint-plugin/README.md, checked.
#   1. `cmake --install BUILD --prefix TMP/prefix`;
#   2. examples/joint-plugin configured against TMP/prefix only (CMAKE_PREFIX_PATH, no package
#      registry) and built: the package config it found must be the installed one;
#   3. TMP/prefix/bin/jointbench (which must run on TMP/prefix/lib/libjointbench.so) lists the
#      joint type with `joints --plugin`, and solves the example scene with --plugin (the scene
#      without its `plugins:` line) and through the scene's own `plugins:` (the scene copied
#      next to the plug-in's build folder, as the README lays it out), with newton-rtr and with
#      ceres-energy (the joint's sum-of-squares form); each joint angle must be the rigid-link
#      root of k1 phi + k3 phi^3 = -F L cos(phi) within 1e-5 (the beams are stiff, EI = 1e7);
#   4. the installed binary takes the figure scripts and data from PREFIX/share/jointbench;
#   5. the same plug-in given twice (--plugin and `plugins:`, two spellings of one path) loads
#      once.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER [COMPILER_LAUNCHER]
set -euo pipefail
build=$1 src=$2 cxx=$3 launcher=${4:-}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/jb-plugin-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "plugin.install: FAILED: $*" >&2
  exit 1
}
t0=$SECONDS

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || {
  cat "$tmp/install.log"
  fail "cmake --install"
}
for f in bin/jointbench include/jointbench/models/plugin.h \
  include/jointbench/models/joints/joint_model.h lib/cmake/jointbench/jointbenchConfig.cmake \
  lib/cmake/jointbench/jointbenchConfigVersion.cmake; do
  [[ -e "$tmp/prefix/$f" ]] || fail "the install has no $f"
done
ls "$tmp/prefix"/lib*/libjointbench.so.* >/dev/null 2>&1 || fail "the install has no libjointbench.so.*"
jb=$tmp/prefix/bin/jointbench
lib=$(ldd "$jb" | sed -n 's/.*libjointbench\.so[^ ]* => \([^ ]*\) .*/\1/p')
[[ -n "$lib" && "$(realpath "$lib")" == "$(realpath "$tmp/prefix")"/lib* ]] ||
  fail "bin/jointbench does not run on the installed library: $(ldd "$jb" | grep jointbench)"
echo "plugin.install: installed in $((SECONDS - t0)) s"
# The scripts and data are found in the prefix's share/jointbench, not in the source tree: the
# binary says where, and `solve --plot` runs the installed paper/plot_shape.py.
data=$("$jb" --version | sed -n 's/^data: //p')
[[ "$(realpath "$data")" == "$(realpath "$tmp/prefix")/share/jointbench" ]] ||
  fail "bin/jointbench takes its data from '$data', not $tmp/prefix/share/jointbench"
for f in paper/figures.py paper/plot_shape.py data/reference/beamdyn.json data/scenes/euler_column.yaml; do
  [[ -f "$data/$f" ]] || fail "the install has no share/jointbench/$f"
done
(cd "$tmp" && "$jb" solve "$data/data/scenes/euler_column.yaml" --plot "$tmp/column.png" \
  2>"$tmp/err" >/dev/null) || fail "installed solve --plot: $(cat "$tmp/err")"
[[ -s "$tmp/column.png" ]] || fail "installed solve --plot wrote no picture"
# The installed Python module (when the build has one): found with PYTHONPATH set to the
# prefix's site-packages only, on the installed library, with the binary's version.
if [[ -n "$(ls "$build"/python/jointbench*.so 2>/dev/null)" ]]; then
  site=$(ls -d "$tmp/prefix"/lib*/python3*/dist-packages 2>/dev/null | head -1)
  [[ -n "$site" ]] || fail "the install has no lib/python3.X/dist-packages"
  version=$("$jb" --version | awk 'NR == 1 {print $2}')
  (cd "$tmp" && env -u PYTHONPATH PYTHONPATH="$site" /usr/bin/python3 -c "
import jointbench, sys
assert jointbench.__file__.startswith('$site'), jointbench.__file__
assert jointbench.__version__ == '$version', (jointbench.__version__, '$version')
r = jointbench.solve(jointbench.load_scene('$src/data/scenes/euler_column.yaml'))
assert r.converged, r.status
") || fail "import jointbench from $site"
  pylib=$(ldd "$site"/jointbench*.so | sed -n 's/.*libjointbench\.so[^ ]* => \([^ ]*\) .*/\1/p')
  [[ "$(realpath "$pylib")" == "$(realpath "$tmp/prefix")"/lib* ]] ||
    fail "the installed module does not run on the installed library: $pylib"
  echo "plugin.install: the Python module imports from $site"
fi

# The example, as an out-of-tree project against the installed prefix only.
mkdir -p "$tmp/example"
cp "$src"/examples/joint-plugin/{CMakeLists.txt,cubic_pivot.cc,cubic_pivot.yaml} "$tmp/example/"
configure=(cmake -S "$tmp/example" -B "$tmp/example/build" -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$tmp/prefix"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
[[ -z "$launcher" ]] || configure+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
"${configure[@]}" >"$tmp/configure.log" 2>&1 || {
  cat "$tmp/configure.log"
  fail "configuring examples/joint-plugin"
}
found=$(sed -n 's/^jointbench_DIR:PATH=//p' "$tmp/example/build/CMakeCache.txt")
[[ "$found" == "$tmp/prefix/"* ]] || fail "the example found jointbench at '$found', not in $tmp/prefix"
cmake --build "$tmp/example/build" >"$tmp/build.log" 2>&1 || {
  cat "$tmp/build.log"
  fail "building examples/joint-plugin"
}
plugin=$tmp/example/build/libjointbench_cubic_pivot.so
[[ -f "$plugin" ]] || fail "no $plugin"
echo "plugin.install: configured and built the example in $((SECONDS - t0)) s"

"$jb" joints --plugin "$plugin" | grep -q "cubic-pivot" || fail "joints --plugin does not list cubic-pivot"
"$jb" joints | grep -q "cubic-pivot" && fail "joints without the plug-in lists cubic-pivot"

# The expected angle: Newton on phi + 2 phi^3 + cos(phi) = 0 (k1 = 1, k3 = 2, F = L = 1).
expected=$(/usr/bin/python3 -c '
import math
p = -0.5
for _ in range(50):
    p -= (p + 2 * p**3 + math.cos(p)) / (1 + 6 * p * p - math.sin(p))
print(repr(p))')
check() {  # JSON_FILE WHAT
  /usr/bin/python3 - "$1" "$expected" "$2" <<'PY' || fail "$2"
import json, sys
j = json.load(open(sys.argv[1]))
phi, expected = j["joints"][0]["angle"], float(sys.argv[2])
assert j["joints"][0]["type"] == "cubic-pivot", j["joints"][0]
assert j["solver"]["status"] == "converged", j["solver"]
assert abs(phi - expected) < 1e-5, f"{sys.argv[3]}: angle {phi}, expected {expected}"
print(f"plugin.install: {sys.argv[3]}: angle {phi:.10f} (rigid links {expected:.10f})")
PY
}
grep -v '^plugins:' "$tmp/example/cubic_pivot.yaml" >"$tmp/no_plugins.yaml"
"$jb" solve "$tmp/no_plugins.yaml" --plugin "$plugin" --json "$tmp/flag.json" 2>"$tmp/err" ||
  fail "solve --plugin: $(cat "$tmp/err")"
check "$tmp/flag.json" "solve --plugin"
"$jb" solve "$tmp/example/cubic_pivot.yaml" --json "$tmp/key.json" 2>"$tmp/err" ||
  fail "solve with the scene's plugins key: $(cat "$tmp/err")"
check "$tmp/key.json" "solve with the scene's plugins key"
"$jb" solve "$tmp/example/cubic_pivot.yaml" --solver ceres-energy --json "$tmp/ceres.json" \
  2>"$tmp/err" || fail "solve --solver ceres-energy: $(cat "$tmp/err")"
check "$tmp/ceres.json" "solve --solver ceres-energy (sum of squares)"
"$jb" solve "$tmp/example/cubic_pivot.yaml" --plugin "$tmp/example/build/../build/$(basename "$plugin")" \
  --json "$tmp/twice.json" 2>"$tmp/err" || fail "solve with the plug-in twice: $(cat "$tmp/err")"
check "$tmp/twice.json" "solve with the plug-in given twice"
# Without the plug-in the joint's keys are unknown: exit 2 naming the joint.
set +e
"$jb" solve "$tmp/no_plugins.yaml" 2>"$tmp/err" >/dev/null
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "solve without the plug-in: exit $rc, expected 2"
grep -q "key 'joints\[0\]" "$tmp/err" || fail "solve without the plug-in: $(cat "$tmp/err")"
echo "plugin.install: passed in $((SECONDS - t0)) s"
