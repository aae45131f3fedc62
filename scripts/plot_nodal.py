#!/usr/bin/python3
"""x_signal(t) of Nodal/FurinA runs for several FurinA levels (thesis fig. 5.2E, ch. 5).

Usage: plot_nodal.py --out x_signal.png --csv x_signal_by_furin.csv [--at-min 180] RUN_DIR...

Each RUN_DIR is a `cellmatrix run scenarios/ch5/nodal.toml` folder: the FurinA level is read
from summary.json (parameters.furin), x_signal(t) from signal.csv (an empty field = no node
above the threshold). Writes the PNG (left: x_signal(t) per F; right: x_signal at --at-min vs F,
the panel of fig. 5.2E, with "no signal" drawn as 0) and one combined CSV
`furin_mol_per_l,time_min,x_signal_um`, sorted by F. Needs Debian's python3-matplotlib and
python3-numpy (scripts/install-deps.sh), hence /usr/bin/python3.
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")  # no display: write files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_run(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    times, xs = [], []
    with open(os.path.join(run_dir, "signal.csv"), newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        if header != ["time_min", "x_signal_um"]:
            sys.exit(f"error: {run_dir}/signal.csv: unexpected header {header}")
        for time_min, x_um in reader:
            times.append(float(time_min))
            xs.append(float(x_um) if x_um else math.nan)
    return {
        "dir": run_dir,
        "furin": float(summary["parameters"]["furin"]),
        "length_um": float(summary["length_um"]),
        "time": np.array(times),
        "x": np.array(xs),
    }


def write_atomically(path, write):
    """Writes through a temporary file in the same folder, renamed when complete."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, temp = tempfile.mkstemp(prefix=os.path.basename(path) + ".tmp.", dir=folder)
    os.close(fd)
    try:
        write(temp)
        os.replace(temp, path)
    except BaseException:
        if os.path.exists(temp):
            os.remove(temp)
        raise


def write_combined_csv(runs, path):
    def write(temp):
        with open(temp, "w", newline="") as f:
            out = csv.writer(f, lineterminator="\n")
            out.writerow(["furin_mol_per_l", "time_min", "x_signal_um"])
            for run in runs:
                for t, x in zip(run["time"], run["x"]):
                    out.writerow([repr(run["furin"]), repr(float(t)),
                                  "" if math.isnan(x) else repr(float(x))])

    write_atomically(path, write)


def x_at(run, time_min):
    index = np.flatnonzero(np.isclose(run["time"], time_min))
    if index.size == 0:
        sys.exit(f"error: {run['dir']}: no x_signal at t = {time_min:g} min")
    return run["x"][index[0]]


def plot(runs, path, at_min):
    furins = np.array([r["furin"] for r in runs])
    colours = plt.cm.viridis(furins / max(furins.max(), 1e-300) * 0.9)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.4),
                                      gridspec_kw={"width_ratios": [1.6, 1]})
    for run, colour in zip(runs, colours):
        label = "F = 0" if run["furin"] == 0 else f"F = {run['furin'] * 1e6:g}·10⁻⁶ mol/L"
        if np.all(np.isnan(run["x"])):
            label += " (no signal)"
        left.plot(run["time"], run["x"], color=colour, lw=2, label=label)
    length = max(r["length_um"] for r in runs)
    left.axvline(at_min, color="0.6", ls=":", lw=1)
    left.set_xlim(0, max(r["time"][-1] for r in runs))
    left.set_ylim(0, 1.05 * length)
    left.set_xlabel("time t [min]")
    left.set_ylabel("x_signal(t) [µm]")
    left.set_title("extent of S_e above threshold")
    left.legend(fontsize=8, loc="upper left")

    x_at_time = np.array([x_at(r, at_min) for r in runs])
    reached = np.nan_to_num(x_at_time, nan=0.0)  # no node above the threshold: range 0
    right.plot(furins * 1e6, reached, color="0.3", lw=1, zorder=1)
    right.scatter(furins * 1e6, reached, c=colours, s=50, zorder=2, edgecolors="k")
    right.set_xlabel("FurinA F [10⁻⁶ mol/L]")
    right.set_ylabel(f"x_signal({at_min:g} min) [µm]")
    right.set_ylim(0, 1.05 * length)
    right.set_title(f"signal range at {at_min:g} min (fig. 5.2E)")
    fig.suptitle("Nodal/FurinA model (thesis ch. 5), threshold 4.15e-10 mol/L", fontsize=11)
    fig.tight_layout()

    def write(temp):
        fig.savefig(temp, dpi=120, format="png")

    write_atomically(path, write)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="run folders of cellmatrix run")
    parser.add_argument("--out", required=True, help="PNG to write")
    parser.add_argument("--csv", required=True, help="combined CSV to write")
    parser.add_argument("--at-min", type=float, default=180.0,
                        help="time of the right panel [min] (fig. 5.2E: 180)")
    args = parser.parse_args()
    runs = sorted((read_run(d) for d in args.runs), key=lambda r: r["furin"])
    write_combined_csv(runs, args.csv)
    plot(runs, args.out, args.at_min)
    for run in runs:
        x = x_at(run, args.at_min)
        shown = "no signal" if math.isnan(x) else f"{x:g} um"
        print(f"F = {run['furin']:g} mol/L: x_signal({args.at_min:g} min) = {shown}")


if __name__ == "__main__":
    main()
