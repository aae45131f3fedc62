#!/usr/bin/python3
"""Fig. 7.1: a search for a focal-adhesion (ch. 4, model M2) parameter set that forms
networks (issue 17, item 1).

The thesis shows fig. 7.1 as a preliminary result without its parameters. At the scenario's
values (scenarios/ch7/fa_network.toml) the cells cluster, mostly at the clamped border
(docs/validation-notes.md, row 7.1). This script runs the scenario on 200² sites for 1000 MCS
under each condition below, one run each (seed 1, as `cellmatrix run` gives), and reports for
each the compactness and skeleton length of the tissue at the end (metrics.csv), the contacts
per cell, the mean cell area and the mean distance of the cells' centroids to the nearest
lattice border at the start and at the end (points spread uniformly over 200² sites lie 33 sites
from it on average; cells that gathered at the clamped border lie closer) and how far a cell's
centroid moved from start to end (a cell spread to 600 sites has a radius of ≈ 14). Usage:

  scripts/experiments/fa_network_search.py [--build build]
                                           [--out runs/experiments/fa_network_search]
                                           [--jobs 2] [--only NAME ...]

A condition whose run folder already holds a finished run is not run again. Writes
OUT/fa_network_search.csv and prints one line per condition.
"""

from __future__ import annotations

import csv
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts" / "figures"))

from figlib import cells_table, experiment_parser, experiment_paths, last_metric  # noqa: E402

J_CONTACT = 'energy.adhesion.J={"cell:medium"=0.00625,"cell:cell"=%s}'
CONDITIONS = {
    "base27": ["init.0.count=27"],  # the scenario's density (60 cells on 300²)
    "sparse15": ["init.0.count=15"],
    "jcc27": ["init.0.count=27", J_CONTACT % "0.003"],  # cell–cell contacts favoured
    "jcc15": ["init.0.count=15", J_CONTACT % "0.003"],
    "jcc0_27": ["init.0.count=27", J_CONTACT % "0.0"],
    "sig27": ["init.0.count=27", "yield.stress_half=1000"],  # stronger reinforcement
    "sigjcc15": ["init.0.count=15", "yield.stress_half=1000", J_CONTACT % "0.003"],
    "m1_27": ["init.0.count=27", "yield.reinforcement=0"],  # model M1
    "e50_27": ["init.0.count=27", "substrate.youngs_modulus=50000"],  # elongated cells (fig. 4.3)
    # Smaller cells (≈ 250 sites alone instead of 500–1000) at a higher density.
    "small60": ["init.0.count=60", "energy.compression.lambda=8e-4"],
    "small60_e50": ["init.0.count=60", "energy.compression.lambda=8e-4",
                    "substrate.youngs_modulus=50000"],
    "small60_e1": ["init.0.count=60", "energy.compression.lambda=8e-4",
                   "substrate.youngs_modulus=1000"],
}
SIZE, MCS = 200, 1000


def run(binary: Path, out: Path, sets: list[str]) -> None:
    if (out / "summary.json").exists():
        return
    cmd = [str(binary), "run", str(REPO / "scenarios/ch7/fa_network.toml"), "--mcs", str(MCS),
           "--out", str(out), "--overwrite", "--quiet",
           "--set", f"lattice.width={SIZE}", "--set", f"lattice.height={SIZE}",
           "--set", "output.metrics_every=100", "--set", "output.frame_every=250",
           "--set", 'output.metrics=["compactness","branch_length_total","contacts_per_cell"]']
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def border_distance(cells) -> float:
    """Mean distance (sites) of the cells' centroids to the nearest lattice border."""
    x, y = cells["centroid_x_px"], cells["centroid_y_px"]
    edge = SIZE - 1
    return float(((x.clip(upper=edge - x)).clip(upper=y).clip(upper=edge - y)).mean())


def summarise(name: str, out: Path) -> list:
    cells = cells_table(out)
    first = cells[cells["mcs"] == cells["mcs"].min()]
    last = cells[cells["mcs"] == cells["mcs"].max()]
    return [name, " ".join(CONDITIONS[name]), last_metric(out, "compactness"),
            last_metric(out, "branch_length_total"), last_metric(out, "contacts_per_cell"),
            float(last["area_px"].mean()), border_distance(first), border_distance(last),
            displacement(first, last)]


def displacement(first, last) -> float:
    """Mean distance (sites) a cell's centroid moved between two sets of rows."""
    a = first.set_index("cell")[["centroid_x_px", "centroid_y_px"]]
    b = last.set_index("cell")[["centroid_x_px", "centroid_y_px"]].reindex(a.index)
    return float((((b - a) ** 2).sum(axis=1) ** 0.5).mean())


def main() -> int:
    args = experiment_parser(__doc__, "runs/experiments/fa_network_search").parse_args()
    binary, out = experiment_paths(args, REPO)
    names = [n for n in CONDITIONS if not args.only or n in args.only]
    with ThreadPoolExecutor(args.jobs) as pool:
        list(pool.map(lambda n: run(binary, out / n, CONDITIONS[n]), names))
    table = [summarise(n, out / n) for n in names]
    for row in table:
        print(f"{row[0]}: compactness {row[2]:.3f}, skeleton {row[3]:.0f} sites, "
              f"contacts/cell {row[4]:.2f}, mean area {row[5]:.0f} sites, "
              f"distance to the border {row[6]:.0f} → {row[7]:.0f} sites, "
              f"moved {row[8]:.0f} sites", flush=True)
    with open(out / "fa_network_search.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["condition", "sets", "compactness", "skeleton_length", "contacts_per_cell",
                    "mean_area_px", "border_distance_start", "border_distance_end",
                    "displacement"])
        w.writerows(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
