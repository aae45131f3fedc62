"""Shared machinery of the thesis-figure reproductions (scripts/figures/reproduce.py).

A figure runs one or more ensembles through `cellmatrix sweep` (or `cellmatrix run` for the
deterministic Nodal model), reduces every run folder to a few numbers, aggregates them per
parameter value (mean, standard deviation, n), writes the figure's CSV and plot, and checks
the expectation of docs/validation.md. Nothing here knows a result in advance: every number
in a verdict comes from the run folders of this invocation.

Run and sweep folders are read through the project's Python API (cm.open_run, cm.open_sweep:
python/cellmatrix), the package of the build that holds the binary (BUILD/python), so that a
figure and a user's notebook read a run the same way; tables come as pandas DataFrames.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

REPO = Path(__file__).resolve().parents[2]


@dataclass
class Context:
    """Where a reproduction runs and how large it is."""

    binary: Path
    out: Path  # this figure's output folder
    size: str  # "quick" or "full"
    jobs: int
    # Words put before `cellmatrix sweep` (e.g. ["srun", "--mpi=pmix"]): an MPI launcher that
    # spreads each figure's sweeps over the ranks of a cluster allocation; empty: one process.
    launcher: list[str] = field(default_factory=list)
    # Σ of the runs' own wall times (runs.csv), reused finished runs included: the ensemble's
    # cost in run-seconds, whatever this invocation had to redo.
    run_seconds: float = 0.0
    # Runs found finished (reused) and runs computed by this invocation.
    reused_runs: int = 0
    new_runs: int = 0

    @property
    def quick(self) -> bool:
        return self.size == "quick"


@dataclass
class Verdict:
    passed: bool
    measured: str  # the measured values with error bars, one line of text


@dataclass
class Figure:
    key: str  # "4.2"
    title: str
    expectation: str  # the row of docs/validation.md
    reproduce: Callable[[Context], Verdict]
    ci: bool = False  # part of the quick set run in CI


def figure_slug(key: str) -> str:
    """ASCII folder/file stem of a figure key: "4.2" → "fig_4_2", "3.3–3.5" → "fig_3_3-3_5"."""
    return "fig_" + key.replace(".", "_").replace("–", "-")


@dataclass
class Sweep:
    """One ensemble: the scenario × the Cartesian product of `vary` × replicates."""

    scenario: str
    vary: dict[str, list[str]]
    replicates: int
    mcs: int
    sets: list[str] = field(default_factory=list)


_PACKAGES: dict[str, object] = {}


def cellmatrix_package(binary: Path):
    """The `cellmatrix` Python package built beside `binary` (BUILD/python), imported once."""
    folder = Path(binary).resolve().parent / "python"
    if str(folder) not in _PACKAGES:
        if not (folder / "cellmatrix" / "__init__.py").is_file():
            raise RuntimeError(f"{folder}: no cellmatrix Python package beside {binary} "
                               "(build the folder with `cmake --build BUILD`, which makes it)")
        sys.path.insert(0, str(folder))
        import cellmatrix
        if Path(cellmatrix.__file__).resolve().parent != (folder / "cellmatrix").resolve():
            raise RuntimeError(f"imported cellmatrix from {cellmatrix.__file__}, not {folder}")
        _PACKAGES[str(folder)] = cellmatrix
    return _PACKAGES[str(folder)]


# The package of the binary the figures run (set by reproduce.py through use_build()).
_CM = None


def use_build(binary: Path) -> None:
    global _CM
    _CM = cellmatrix_package(binary)


def experiment_parser(doc: str, default_out: str) -> argparse.ArgumentParser:
    """The options every scripts/experiments/ script takes: --build, --out, --jobs, --only."""
    parser = argparse.ArgumentParser(description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default=default_out)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", nargs="*", help="condition names (default: all)")
    return parser


def experiment_paths(args: argparse.Namespace, repo: Path) -> tuple[Path, Path]:
    """The binary and output folder of an experiment's parsed options; run folders are then
    read through that build's Python package."""
    binary = (repo / args.build / "cellmatrix").resolve()
    use_build(binary)
    return binary, (repo / args.out).resolve()


def cm():
    if _CM is None:
        raise RuntimeError("figlib.use_build(binary) was not called")
    return _CM


def open_run(run_dir: Path):
    return cm().open_run(run_dir)


def count_done(runs: list[dict]) -> int:
    return sum(r["status"] == "done" for r in runs)


def done_runs(sweep_dir: Path) -> int:
    """Finished runs of a sweep folder that the same command would reuse (0 without one;
    a folder of another plan is refused by the sweep itself)."""
    return count_done(cm().open_sweep(sweep_dir).plan()) if (sweep_dir / "runs.csv").exists() \
        else 0


def run_sweep(ctx: Context, name: str, sweep: Sweep) -> list[dict]:
    """Runs (or resumes) a sweep into ctx.out/name; returns runs.csv rows with a `dir` key."""
    out = ctx.out / name
    cmd = ctx.launcher + [str(ctx.binary), "sweep", str(REPO / sweep.scenario),
                          "--replicates", str(sweep.replicates), "--mcs", str(sweep.mcs), "--jobs", str(ctx.jobs), "--out",
           str(out), "--quiet"]
    for key, values in sweep.vary.items():
        cmd += ["--vary", f"{key}={','.join(values)}"]
    for s in sweep.sets:
        cmd += ["--set", s]
    done_before = done_runs(out)
    subprocess.run(cmd, check=True)
    rows = cm().open_sweep(out).plan()
    ctx.reused_runs += done_before
    ctx.new_runs += count_done(rows) - done_before
    ctx.run_seconds += sum(float(r["wall_time_s"] or 0.0) for r in rows)
    for row in rows:
        if row["status"] != "done":
            raise RuntimeError(f"{out}: run {row['run']} is {row['status']}")
    return rows


def run_single(ctx: Context, name: str, scenario: str, sets: list[str]) -> Path:
    out = ctx.out / name
    cmd = [str(ctx.binary), "run", str(REPO / scenario), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    started = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    ctx.run_seconds += time.time() - started
    ctx.new_runs += 1
    return out


_TRACK_ANALYSES: dict[tuple[str, str], dict] = {}


def track_analysis(ctx: Context, run_dir: Path) -> dict:
    """RUN_DIR/analysis.json from `cellmatrix analyze RUN_DIR --tracks-only`: the C++ measures
    of a run's cells.csv and metrics.csv (D pooled and per cell, D from the origin eq. 2.10,
    durotaxis speed, contacts made). The figures read these rather than computing them here,
    so that a figure, `cellmatrix analyze` and the Python API give one number. Analysed once
    per run folder and binary in this process (a figure asks for several measures of a run)."""
    key = (str(ctx.binary), str(Path(run_dir).resolve()))
    if key not in _TRACK_ANALYSES:
        subprocess.run([str(ctx.binary), "analyze", str(run_dir), "--tracks-only"], check=True,
                       stdout=subprocess.DEVNULL)
        with open(Path(run_dir) / "analysis.json") as f:
            _TRACK_ANALYSES[key] = json.load(f)
    return _TRACK_ANALYSES[key]


def number(value) -> float:
    """A JSON number, or NaN for null (a measure the run could not give)."""
    return math.nan if value is None else float(value)


def column(table, name: str) -> np.ndarray:
    """A column of a run's table as floats (NaN where the CSV cell is empty)."""
    return table[name].to_numpy(dtype=float)


def cells_table(run_dir: Path):
    """The run's cells.csv (DataFrame)."""
    return open_run(run_dir).cells


def metrics_table(run_dir: Path):
    """The run's metrics.csv (DataFrame)."""
    return open_run(run_dir).metrics


def last_sample(table):
    """The rows of the table's last sample (its largest MCS)."""
    return table[table["mcs"] == table["mcs"].max()]


def sample_at(table, mcs: int):
    """The rows of the last sample taken at or before `mcs`."""
    when = table["mcs"][table["mcs"] <= mcs].max()
    return table[table["mcs"] == when]


def scenario_spacing(run_dir: Path) -> float:
    """Lattice spacing (µm) from the run folder's resolved scenario.toml."""
    return float(open_run(run_dir).scenario["lattice"]["spacing"])


@dataclass
class Stat:
    mean: float
    sd: float
    n: int

    @property
    def sem(self) -> float:
        return self.sd / math.sqrt(self.n) if self.n > 1 else math.nan

    def scaled(self, factor: float) -> "Stat":
        """The same statistic of the values × factor (for plotting on a shared axis)."""
        return Stat(factor * self.mean, abs(factor) * self.sd, self.n)

    def text(self, fmt: str = "{:.3g}") -> str:
        return f"{fmt.format(self.mean)} ± {fmt.format(self.sd)} (n={self.n})"


def stat(values) -> Stat:
    v = np.asarray([x for x in values if not math.isnan(x)], dtype=float)
    if v.size == 0:
        return Stat(math.nan, math.nan, 0)
    return Stat(float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size))


def group(rows: list[dict], key: str | list[str],
          value: Callable[[dict], float]) -> dict[str | tuple, Stat]:
    """Per distinct value of runs.csv column `key` (in first-seen order): Stat of value(row).
    With a list of columns, per distinct tuple of their values."""
    out: dict[str | tuple, list[float]] = {}
    for r in rows:
        k = tuple(r[c] for c in key) if isinstance(key, list) else r[key]
        out.setdefault(k, []).append(value(r))
    return {k: stat(v) for k, v in out.items()}


def stretch_axis_deg(stretch_angle_deg: float) -> float:
    """The stretch axis from +x for a scenario's `stretch_angle_deg` (0 pulls along y); the
    C++ twin is substrate/boundary_conditions.hpp stretch_axis_deg."""
    return (90.0 + float(stretch_angle_deg)) % 180.0


def axial_mean_deg(angles_deg) -> tuple[float, float]:
    """Mean axis (deg, [0, 180)) and resultant length R of axial data (doubled angles); NaNs
    for no data."""
    a = np.radians(2.0 * np.asarray(angles_deg, dtype=float))
    if a.size == 0:
        return math.nan, math.nan
    c, s = np.mean(np.cos(a)), np.mean(np.sin(a))
    return float(np.degrees(np.arctan2(s, c)) / 2.0 % 180.0), float(np.hypot(c, s))


def axial_difference_deg(a: float, b: float) -> float:
    d = abs(a - b) % 180.0
    return min(d, 180.0 - d)


def last_metric(run_dir, name: str) -> float:
    """The value of `name` in the last row of the run's metrics.csv."""
    return float(metrics_table(run_dir)[name].iloc[-1])


def welch_z(a: Stat, b: Stat) -> float:
    """(a − b) in standard errors of the difference (Welch); ±inf for different means without
    spread, 0 for equal ones."""
    se = math.sqrt((a.sd**2 / max(a.n, 1)) + (b.sd**2 / max(b.n, 1)))
    if se > 0:
        return (a.mean - b.mean) / se
    return 0.0 if a.mean == b.mean else math.copysign(math.inf, a.mean - b.mean)


def welch_greater(a: Stat, b: Stat, z: float = 2.0) -> bool:
    """a > b by more than z standard errors of the difference (Welch)."""
    se = math.sqrt((a.sd**2 / max(a.n, 1)) + (b.sd**2 / max(b.n, 1)))
    return a.mean - b.mean > z * se


def write_table(path: Path, header: list[str], rows: list[list]) -> None:
    tmp = path.with_suffix(path.suffix + ".partial")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, path)


def per_value_table(ctx: Context, rows, key: str, measures: dict) -> dict[str, dict[str, Stat]]:
    """Aggregates every measure per value of `key`, writes figure.csv, returns the stats."""
    stats = {name: group(rows, key, fn) for name, fn in measures.items()}
    values = list(next(iter(stats.values())).keys())
    header = [key]
    for name in measures:
        header += [f"{name}_mean", f"{name}_sd", f"{name}_n"]
    table = []
    for v in values:
        line = [v]
        for name in measures:
            s = stats[name][v]
            line += [s.mean, s.sd, s.n]
        table.append(line)
    write_table(ctx.out / "figure.csv", header, table)
    return stats


COLLECTIVE_METRICS = ['output.metrics=["cell_count","compactness","branch_length_total"]']


def collective_sweep(ctx: Context, scenario: str, moduli: list[str], replicates: int, mcs: int,
                     sets: list[str]):
    """Figs. 2.5, 2.6 and 7.1: the pattern after the run against stiffness. Returns the
    tissue's compactness (largest component / its convex hull) and skeleton length (§6.4.4
    measures, metrics.csv) per modulus (figure.csv), and the last frame of each modulus's first
    run."""
    sets = [f"output.metrics_every={mcs // 4}", f"output.frame_every={mcs}"] + \
        COLLECTIVE_METRICS + sets
    rows = run_sweep(ctx, "sweep", Sweep(scenario, {"substrate.youngs_modulus": moduli},
                                         replicates=replicates, mcs=mcs, sets=sets))
    key = "substrate.youngs_modulus"
    s = per_value_table(ctx, rows, key, {
        "compactness": lambda r: last_metric(r["dir"], "compactness"),
        "skeleton_length": lambda r: last_metric(r["dir"], "branch_length_total")})
    frames = []
    for m in moduli:
        first = next(r for r in rows if r[key] == m)
        frame = last_frame(first["dir"])
        if frame is not None:
            frames.append((f"{float(m) / 1e3:g} kPa", frame))
    return s["compactness"], s["skeleton_length"], frames


def pattern_text(compactness: dict[str, Stat], skeleton: dict[str, Stat], moduli: list[str]) -> str:
    """The measured line of a collective_sweep row: compactness and skeleton length per E."""
    return ("compactness " + ", ".join(f"{float(m) / 1e3:g} kPa {compactness[m].text()}"
                                       for m in moduli)
            + "; skeleton length " + ", ".join(f"{float(m) / 1e3:g} kPa "
                                               f"{skeleton[m].text('{:.0f}')}" for m in moduli)
            + " sites")


def pyplot():
    """matplotlib.pyplot on the file-only Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: Path) -> None:
    """Writes the figure to path through a temporary file, so no half-written plot is left."""
    tmp = path.with_name(path.stem + ".partial.png")
    fig.savefig(tmp)
    os.replace(tmp, path)


def plot_errorbars(path: Path, series: dict[str, tuple[list[float], list[Stat]]], xlabel: str,
                   ylabel: str, title: str, logx: bool = False,
                   xticklabels: list[str] | None = None) -> None:
    """Mean ± SD bands per series; `xticklabels` names categorical x positions 0, 1, ..."""
    plot_errorbar_panels(path, [(series, ylabel, title)], xlabel, logx, xticklabels)


def plot_errorbar_panels(path: Path,
                         panels: list[tuple[dict[str, tuple[list[float], list[Stat]]], str, str]],
                         xlabel: str, logx: bool = False,
                         xticklabels: list[str] | None = None) -> None:
    """Side by side, one plot_errorbars panel per (series, ylabel, title), sharing the x axis
    (the thesis's figure panels C and D, say)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 3.4), dpi=120,
                             squeeze=False)
    for ax, (series, ylabel, title) in zip(axes[0], panels):
        for label, (xs, stats) in series.items():
            m = np.array([s.mean for s in stats])
            sd = np.array([s.sd for s in stats])
            ax.plot(xs, m, "o-", label=label)
            ax.fill_between(xs, m - sd, m + sd, alpha=0.25)
        if logx:
            ax.set_xscale("log")
        if xticklabels is not None:
            ax.set_xticks(range(len(xticklabels)), xticklabels)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        if len(series) > 1:
            ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def last_frame(run_dir: Path) -> Path | None:
    """The run's last PNG frame (frames/mcs_NNNNNN.png), None without frames."""
    frames = open_run(run_dir).frames  # by MCS, ascending
    return frames[max(frames)] if frames else None


def plot_frames(path: Path, frames: list[tuple[str, Path]], title: str) -> None:
    """A row of run frames with titles (the thesis's panels of patterns, e.g. fig. 2.5A)."""
    import matplotlib.image as mpimg

    plt = pyplot()

    fig, axes = plt.subplots(1, len(frames), figsize=(2.6 * len(frames), 2.9), dpi=120,
                             squeeze=False)
    for ax, (label, frame) in zip(axes[0], frames):
        ax.imshow(mpimg.imread(frame))
        ax.set_title(label, fontsize=8)
        ax.axis("off")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def reproduction_wall_time(ctx: Context, wall_time: float) -> tuple[float | None, int | None]:
    """The wall time of the invocation that computed the whole ensemble, with its --jobs: this
    one's when it reused no run; the recorded ones when this invocation only re-aggregated
    finished runs; (None, None) when the ensemble was assembled over several resumed
    invocations."""
    if ctx.reused_runs == 0:
        return wall_time, ctx.jobs
    previous = ctx.out / "result.json"
    if ctx.new_runs == 0 and previous.exists():
        recorded = json.loads(previous.read_text())
        return recorded.get("reproduction_wall_time_s"), recorded.get("jobs")
    return None, None


def finish(ctx: Context, fig: Figure, verdict: Verdict, started: float) -> dict:
    wall_time = round(time.time() - started, 1)
    reproduction, jobs = reproduction_wall_time(ctx, wall_time)
    result = {
        "figure": fig.key,
        "title": fig.title,
        "expectation": fig.expectation,
        "measured": verdict.measured,
        "passed": bool(verdict.passed),
        "size": ctx.size,
        "wall_time_s": wall_time,
        "reproduction_wall_time_s": reproduction,
        "jobs": jobs,  # of the invocation that computed the ensemble
        "run_seconds": round(ctx.run_seconds, 1),
        "plot": str(ctx.out / "plot.png"),
        "build": subprocess.run([str(ctx.binary), "--version"], capture_output=True,
                                text=True).stdout.strip(),
    }
    tmp = ctx.out / "result.json.partial"
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    os.replace(tmp, ctx.out / "result.json")
    status = "PASS" if verdict.passed else "FAIL"
    print(f"fig {fig.key}: {status} — {verdict.measured} ({result['wall_time_s']} s wall, "
          f"{result['run_seconds']} run-seconds)")
    sys.stdout.flush()
    return result
