#!/usr/bin/env bash
# install_tree test: `cmake --install BUILD --prefix SCRATCH`, then the installed CLI and
# package work from SCRATCH alone. Arguments: BUILD PYTHON PACKAGE_DIR (relative to the prefix).
set -euo pipefail
build=$1 python=$2 package_dir=$3
here=$(cd "$(dirname "$0")" && pwd)
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
test -f "$prefix/share/cellmatrix/scenarios/default.toml"
test -f "$prefix/share/cellmatrix/examples/ch2_network_strain.py"
"$prefix/bin/cellmatrix" --version
cd "$prefix"
PYTHONPATH="$prefix/$(dirname "$package_dir")" "$python" -c '
import cellmatrix as cm, sys
sim = cm.Simulation.default(overrides={"lattice.width": 40, "lattice.height": 40})
sim.step(2)
assert sim.mcs == 2 and sim.lattice.shape == (40, 40)
assert cm.__file__.startswith(sys.argv[1]), cm.__file__
print("installed package:", cm.__file__)
' "$prefix"
# A C++ program: find_package(cellmatrix) from the installed tree alone.
cmake -S "$here/consumer" -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$prefix/consumer-configure.log" 2>&1 ||
  { cat "$prefix/consumer-configure.log"; exit 1; }
cmake --build "$prefix/consumer-build" > "$prefix/consumer-build.log" 2>&1 ||
  { cat "$prefix/consumer-build.log"; exit 1; }
"$prefix/consumer-build/consumer"
