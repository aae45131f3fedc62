#!/usr/bin/env bash
# deb_package test: `cpack -G DEB` of the build gives a package holding the CLI, the Python
# module and the scenarios under /usr, with the shared libraries it needs as dependencies, and
# apt accepts it here (simulated install: nothing is changed on this machine).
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
echo "deb: $(basename "$deb") ($depends)"
