#!/bin/bash
# Per-MCS cost of the scenarios of the full-size rows not yet run here (README, "full size"),
# from one run of each at the row's full lattice: wall time / MCS and the per-phase split of
# summary.json. The README's projection multiplies these by each row's runs × MCS.
#   scripts/cost_probe.sh [BUILD_DIR [MCS]]   (default build, 1000 MCS; ≈ 10 min on one core)
# The first MCS are included: the ch. 3 cells grow from one-site seeds to their ≈ 130 sites in
# ≈ 50 MCS, after which the cost per MCS is steady.
set -euo pipefail
cd "$(dirname "$0")/.."
binary="${1:-build}/cellmatrix"
mcs="${2:-1000}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# probe NAME SCENARIO [--set KEY=VALUE ...]
probe() {
  local name=$1 scenario=$2
  shift 2
  "$binary" run "scenarios/$scenario" --quiet --mcs "$mcs" --out "$scratch/$name" \
    --set output.frame_every=0 --set output.metrics_every=0 --set output.vti_every=0 \
    --set output.substrate_vti_every=0 "$@" > /dev/null
  /usr/bin/python3 - "$scratch/$name/summary.json" "$name" "$mcs" <<'PY'
import json, sys
summary, name, mcs = json.load(open(sys.argv[1])), sys.argv[2], int(sys.argv[3])
phases = " ".join(f"{p['name']}={p['seconds'] / mcs * 1e3:.2f}" for p in summary["time_per_phase"])
print(f"{name} {summary['wall_time_s'] / mcs * 1e3:.2f} ms/MCS ({phases})")
PY
}

probe fig2.4_pair ch2/cell_pair.toml --set substrate.youngs_modulus=12000 --set output.cells_every=10
probe fig2.8_single ch2/single_cell.toml --set substrate.youngs_modulus=12000 --set output.cells_every=5
probe fig3.3_strings_mu0 ch3/strings.toml --set traction.traction=0 --set output.cells_every=250
probe fig3.3_strings ch3/strings.toml --set traction.traction=0.0025 --set output.cells_every=250
for d in 0.05 0.15 0.35 0.5; do
  probe "fig3.5_confluent_d$d" ch3/confluent.toml --set init.0.density=$d --set output.cells_every=0
done
probe fig4.5_durotaxis ch4/durotaxis.toml --set substrate.gradient_slope=20
