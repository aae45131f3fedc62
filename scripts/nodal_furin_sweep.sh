#!/usr/bin/env bash
# Thesis fig. 5.2E / 5.3: the Nodal/FurinA model (scenarios/ch5/nodal.toml) for FurinA levels
# F = 0, 0.5, 1, 2, 3 and 5 ·10⁻⁶ mol/L (table 5.1: 0 to 5e-6), then the x_signal(t) plot.
#   scripts/nodal_furin_sweep.sh BUILD_DIR OUT_DIR     (make figure-nodal)
# Writes OUT_DIR/F_<level>/ (one run folder each), OUT_DIR/x_signal.png and
# OUT_DIR/x_signal_by_furin.csv (furin_mol_per_l,time_min,x_signal_um).
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR OUT_DIR" >&2
  exit 2
fi
build=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
scenario="$here/../scenarios/ch5/nodal.toml"
mkdir -p "$out"
runs=()
for furin in 0 0.5e-6 1e-6 2e-6 3e-6 5e-6; do
  run="$out/F_$furin"
  "$build/cellmatrix" run "$scenario" --set "nodal.furin=$furin" --out "$run" --quiet > /dev/null
  runs+=("$run")
done
# Debian's python3 (python3-matplotlib, python3-numpy); a python3 earlier on PATH may lack them.
/usr/bin/python3 "$here/plot_nodal.py" --out "$out/x_signal.png" \
  --csv "$out/x_signal_by_furin.csv" --at-min 180 "${runs[@]}"
echo "figure: $out/x_signal.png"
