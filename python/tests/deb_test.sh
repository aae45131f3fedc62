#!/usr/bin/env bash
# deb_package test: `cpack -G DEB` of the build gives a package holding the CLI, the Python
# module and the scenarios under /usr, with the shared libraries it needs as dependencies; apt
# accepts it here (simulated install: nothing is changed on this machine), and its payload,
# unpacked into a scratch root, runs: the CLI runs and analyses a scenario of the package, and
# its Python package imports and steps a simulation.
set -euo pipefail
build=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$build" && cpack -G DEB -B "$out" > "$out/cpack.log" 2>&1) || { cat "$out/cpack.log"; exit 1; }
deb=$(ls "$out"/cellmatrix_*.deb)
contents=$(dpkg-deb -c "$deb")
for path in ./usr/bin/cellmatrix ./usr/share/cellmatrix/scenarios/default.toml \
            ./usr/lib/cmake/cellmatrix/cellmatrixConfig.cmake; do
  grep -q " $path\$" <<< "$contents" || { echo "missing $path"; exit 1; }
done
grep -q "dist-packages/cellmatrix/_core" <<< "$contents" || { echo "no Python module"; exit 1; }
depends=$(dpkg-deb -f "$deb" Depends)
for dependency in libcholmod3 libpng16-16 python3-numpy; do
  grep -q "$dependency" <<< "$depends" || { echo "no dependency $dependency: $depends"; exit 1; }
done
apt-get install --simulate "$deb" > "$out/apt.log" 2>&1 || { cat "$out/apt.log"; exit 1; }
root="$out/root"
dpkg-deb -x "$deb" "$root"
"$root/usr/bin/cellmatrix" run "$root/usr/share/cellmatrix/scenarios/default.toml" --mcs 3 \
  --set output.frame_every=0 --out "$out/run" --quiet
"$root/usr/bin/cellmatrix" analyze "$out/run" --tracks-only > /dev/null
test -s "$out/run/cells.csv" || { echo "the packaged CLI wrote no cells.csv"; exit 1; }
site=$(ls -d "$root"/usr/lib/python3*/dist-packages)
# From the scratch folder: python puts the working directory first on its path, and ctest's
# (the build tree's python/) holds the build's own cellmatrix package.
cd "$out"
PYTHONPATH="$site" /usr/bin/python3 -c "
import cellmatrix as cm, sys
assert cm.__file__.startswith('$root'), cm.__file__
sim = cm.Simulation.default()
sim.step(2)
assert sim.mcs == 2 and sim.lattice.ndim == 2 and sim.lattice.max() > 0, sim.mcs
run = cm.open_run('$out/run')
assert len(run.cells) > 0
print('packaged python:', cm.__version__, cm.__file__)
"
echo "deb: $(basename "$deb") ($depends)"
