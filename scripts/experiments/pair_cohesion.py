#!/usr/bin/python3
"""Fig. 2.4 B–D: what makes a cell pair on 12 kPa stay together (issue 11, item 6).

Under the published ch. 2 parameters pairs move apart (docs/validation-notes.md), so pairs
cannot disperse more slowly than single cells. This script varies, one at a time, the
conditions the thesis leaves unstated — the initial distance, J(cell, cell), λ_durotaxis, the
cell–cell durotaxis rule — and reports per condition the centroid separation at 500, 1000 and
2000 MCS, the pair's time-averaged D against single cells' and the fraction of samples in
contact. Usage:

  scripts/experiments/pair_cohesion.py [--build build] [--out runs/experiments/pair_cohesion]
                                       [--replicates 16] [--mcs 2000] [--jobs 2]

Writes OUT/pair_cohesion.csv and prints one line per condition.
"""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts" / "figures"))

from catalogue import msd_dispersion, pair_separation  # noqa: E402
from figlib import Context, cells_table, cm, experiment_parser, experiment_paths, stat  # noqa: E402

CONDITIONS = {
    "published": [],
    "distance_10": ["init.0.distance=10"],
    "distance_20": ["init.0.distance=20"],
    "J_cc_1.5": ['energy.adhesion.J={"endothelial:medium"=1.25,"endothelial:endothelial"=1.5}'],
    "J_cc_0.5": ['energy.adhesion.J={"endothelial:medium"=1.25,"endothelial:endothelial"=0.5}'],
    "lambda_dur_20": ["energy.durotaxis.lambda=20"],
    "cell_cell_cancel": ["energy.durotaxis.cell_cell=cancel"],
}


def sweep(binary: Path, scenario: str, out: Path, sets: list[str], args) -> list[dict]:
    cmd = [str(binary), "sweep", str(REPO / scenario), "--vary",
           "substrate.youngs_modulus=12000", "--replicates", str(args.replicates), "--mcs",
           str(args.mcs), "--jobs", str(args.jobs), "--out", str(out), "--quiet",
           "--set", "output.cells_every=10", "--set", "output.frame_every=0"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return cm().open_sweep(out).plan()


def main() -> int:
    parser = experiment_parser(__doc__, "runs/experiments/pair_cohesion")
    parser.add_argument("--replicates", type=int, default=16)
    parser.add_argument("--mcs", type=int, default=2000)
    args = parser.parse_args()
    binary, out = experiment_paths(args, REPO)
    # The C++ analysis of each run folder (analysis.json) needs only the binary.
    ctx = Context(binary=binary, out=out, size="quick", jobs=args.jobs)
    singles = sweep(binary, "scenarios/ch2/single_cell.toml", out / "singles", [], args)
    d_single = stat([msd_dispersion(ctx, r["dir"]) for r in singles])
    table = []
    for name, sets in CONDITIONS.items():
        if args.only and name not in args.only:
            continue
        pairs = sweep(binary, "scenarios/ch2/cell_pair.toml", out / name, sets, args)
        times = [t for t in (500, 1000, 2000) if t <= args.mcs]
        tables = [cells_table(r["dir"]) for r in pairs]  # read once
        sep = {t: stat([pair_separation(cells, t) for cells in tables]) for t in times}
        d_pair = stat([0.5 * (msd_dispersion(ctx, r["dir"], 1) + msd_dispersion(ctx, r["dir"], 2))
                       for r in pairs])
        line = [name, " ".join(sets)] + [v for t in times for v in (sep[t].mean, sep[t].sd)] + \
            [d_pair.mean, d_pair.sem, d_single.mean, d_single.sem, d_pair.n]
        table.append(line)
        print(f"{name}: separation " + ", ".join(f"{t} MCS {sep[t].text()}" for t in times) +
              f"; D pair {d_pair.mean:.4f} ± {d_pair.sem:.4f} (SE), single "
              f"{d_single.mean:.4f} ± {d_single.sem:.4f} sites²/MCS", flush=True)
    with open(out / "pair_cohesion.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["condition", "sets"] + [f"separation_{t}_{s}" for t in (500, 1000, 2000)
                                            if t <= args.mcs for s in ("mean", "sd")] +
                   ["D_pair", "D_pair_se", "D_single", "D_single_se", "n"])
        w.writerows(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
