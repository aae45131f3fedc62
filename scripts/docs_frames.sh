#!/bin/bash
# Regenerates docs/frames/: one example frame per chapter from the shipped scenarios, with their
# legends, at the MCS named below (`make docs-frames`). Chapter 5's model is one-dimensional and
# has no lattice frames; its picture is the fig. 5.3 plot (docs/figures/fig_5_3_full.png).
#   scripts/docs_frames.sh [BUILD_DIR [NAME ...]]   (NAME: only these frames, e.g. ch7_cyclic_stretch)
set -euo pipefail
cd "$(dirname "$0")/.."
binary="${1:-build}/cellmatrix"
shift || true
only=("$@")
out=docs/frames
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$out"

# frame NAME SCENARIO MCS [--set KEY=VALUE ...]: the scenario's frame at MCS into docs/frames.
frame() {
  local name=$1 scenario=$2 mcs=$3
  shift 3
  if ((${#only[@]})) && [[ ! " ${only[*]} " == *" $name "* ]]; then return; fi
  "$binary" run "scenarios/$scenario" --quiet --mcs "$mcs" --out "$scratch/$name" \
    --set output.frame_every="$mcs" --set output.cells_every=0 --set output.metrics_every=0 "$@"
  cp "$scratch/$name/frames/$(printf 'mcs_%06d.png' "$mcs")" "$out/$name.png"
  echo "$out/$name.png"
}

frame ch2_network ch2/network.toml 500
frame ch3_single_cell_stretch ch3/single_cell_stretch.toml 300
frame ch4_m2_elongation ch4/m2_elongation.toml 1000 --set substrate.youngs_modulus=50000 \
  --set output.frame_background=hydrostatic_stress --set output.strain_lines=false
frame ch6_branching ch6/branching.toml 3000 --set output.pixels_per_site=2 \
  --set output.field_vti_every=0
# Chapter 7 (issue 17): the models the thesis's discussion asks for.
frame ch7_fa_network ch7/fa_network.toml 1000 --set output.strain_lines=false
frame ch7_cyclic_stretch ch7/cyclic_stretch.toml 1000 --set output.strain_lines=false \
  --set output.frame_background=principal_strain
frame ch7_viscoelastic_network ch7/viscoelastic_network.toml 1000
frame ch7_branching_proliferation ch7/branching_proliferation.toml 5000 \
  --set output.pixels_per_site=2 --set output.field_vti_every=0
frame ch7_remodelling_network ch7/remodelling_network.toml 1000
frame ch7_tgfb_branching ch7/tgfb_branching.toml 3000 --set output.pixels_per_site=2 \
  --set output.field_vti_every=0
frame ch7_stiffening_network ch7/stiffening_network.toml 1000
