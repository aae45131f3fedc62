#!/usr/bin/python3
"""The cost curve of the coupled chapter 2 network (issue 16): ms per MCS and peak memory against
lattice size, one process per size (`cellmatrix_scenario_bench cost_curve SIZE`: 60 MCS of
growth, then the median of 3 timed blocks), with the scenario's default solver.

  scripts/cost_curve.py [--build build] [--sizes 100,200,300,500,1000,2000] [--out docs/figures]

Writes OUT/cost_curve.csv (size, ms_per_mcs, solve_ms, peak_rss_mb, strain_error) and
OUT/cost_curve.png: both against the number of sites, with the authors' original code beside
it (REFERENCE_MS: its whole-process times per MCS on this machine, issue 16's paired run).
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
# The original code (2014 C, Jacobi PCG) on the same network set-up, ms per MCS.
REFERENCE_MS = {100: 22.0, 200: 142.0, 300: 355.0}
BENCH_LINE = re.compile(r"^bench: cost_curve_(\d+)_(\w+) (\S+) ")


def measure(build: Path, size: int) -> dict:
    bench = build / "bench" / "cellmatrix_scenario_bench"
    done = subprocess.run([str(bench), "cost_curve", str(size)], check=True, capture_output=True,
                          text=True)
    row = {"size": size}
    for line in done.stdout.splitlines():
        match = BENCH_LINE.match(line)
        if match and int(match.group(1)) == size:
            row[match.group(2)] = float(match.group(3))
    print(done.stderr.strip().splitlines()[-1], flush=True)
    return row


def plot(rows: list[dict], out: Path) -> None:
    sites = [r["size"] ** 2 for r in rows]
    fig, (time_ax, memory_ax) = plt.subplots(1, 2, figsize=(10, 4))
    time_ax.loglog(sites, [r["ms_per_mcs"] for r in rows], "o-", label="cellmatrix (whole MCS)")
    time_ax.loglog(sites, [r["solve_ms"] for r in rows], "s--", label="cellmatrix (solve)")
    time_ax.loglog([s * s for s in REFERENCE_MS], list(REFERENCE_MS.values()), "^-",
                   color="grey", label="original code")
    time_ax.set_xlabel("lattice sites")
    time_ax.set_ylabel("ms per MCS")
    time_ax.set_title("coupled ch. 2 network, one thread")
    time_ax.legend()
    time_ax.grid(True, which="both", alpha=0.3)
    memory_ax.loglog(sites, [r["peak_rss_mb"] for r in rows], "o-")
    memory_ax.set_xlabel("lattice sites")
    memory_ax.set_ylabel("peak resident memory (MB)")
    memory_ax.set_title("memory")
    memory_ax.grid(True, which="both", alpha=0.3)
    for r in rows:
        memory_ax.annotate(f"{r['size']}²", (r["size"] ** 2, r["peak_rss_mb"]), fontsize=8,
                           textcoords="offset points", xytext=(4, -10))
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=Path, default=REPO / "build")
    parser.add_argument("--sizes", default="100,200,300,500,1000,2000")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "figures")
    args = parser.parse_args()
    rows = [measure(args.build, int(size)) for size in args.sizes.split(",")]
    args.out.mkdir(parents=True, exist_ok=True)
    columns = ["size", "ms_per_mcs", "solve_ms", "peak_rss_mb", "strain_error"]
    with open(args.out / "cost_curve.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, args.out / "cost_curve.png")
    print(f"cost curve: {args.out / 'cost_curve.csv'}, {args.out / 'cost_curve.png'}")


if __name__ == "__main__":
    main()
