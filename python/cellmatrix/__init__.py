"""cellmatrix from Python: build a simulation from a scenario file or a dict, step it, look at
its lattice and fields as NumPy arrays and its cells as a pandas DataFrame, attach outputs, and
read finished run folders.

    import cellmatrix as cm
    sim = cm.Simulation.from_file("scenarios/ch2/network.toml",
                                  overrides={"substrate.youngs_modulus": 12000}, seed=3)
    sim.run(100)
    ids = sim.lattice                      # (height, width) cell ids, a read-only view
    strain = sim.field("strain")           # (height, width, 4): ε₁, ε₂, cos, sin
    cells = sim.cells()                    # DataFrame with the cells.csv columns
    sim.measure("compactness")

The arrays are views of the simulation's own memory: they change as it steps (copy them to
keep a snapshot) and are read-only. Scenario problems raise cm.ScenarioError with .file, .line
and .key, as `cellmatrix validate` reports them.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Callable

import numpy as np

from . import _core
from ._core import ScenarioError, measure_names, read_vti

__version__ = _core.__version__  # the C++ library's version; _core.git_hash its commit

__all__ = ["Simulation", "ScenarioError", "describe", "measure_names", "read_vti", "open_run",
           "Run", "open_sweep", "Sweep"]


def _dataframe(columns: dict):
    import pandas as pd  # imported on use: the core API needs NumPy only
    return pd.DataFrame(columns)


class Simulation:
    """A simulation built by the C++ library (the same wiring as `cellmatrix run`)."""

    def __init__(self, core: _core.Simulation):
        self._core = core

    @classmethod
    def from_file(cls, path, overrides: dict | None = None, seed: int | None = None,
                  mcs: int | None = None) -> "Simulation":
        """The scenario file `path`, with `overrides` as `--set KEY=VALUE` would give them."""
        return cls(_core.Simulation.from_file(str(path), overrides or {}, seed, mcs))

    @classmethod
    def from_dict(cls, scenario: dict, overrides: dict | None = None, seed: int | None = None,
                  mcs: int | None = None, directory: str = ".") -> "Simulation":
        """A scenario given as nested dicts and lists, in the layout of a scenario file
        ({"lattice": {"width": 100, ...}, "kinds": [{...}], "energy": {"adhesion": {...}}});
        relative paths in it are taken from `directory`."""
        return cls(_core.Simulation.from_dict(scenario, overrides or {}, seed, mcs, directory))

    @classmethod
    def default(cls, **kwargs) -> "Simulation":
        """The built-in default scenario (scenarios/default.toml)."""
        import tomllib
        return cls.from_dict(tomllib.loads(_core.Simulation.default_scenario_text()), **kwargs)

    # Stepping (the GIL is released while the C++ steps).
    def step(self, n: int = 1) -> None:
        self._core.step(n)

    def run(self, mcs: int | None = None, every: int = 0,
            callback: Callable[["Simulation"], None] | None = None,
            progress: bool = False) -> None:
        """Runs `mcs` MCS (default: the scenario's simulation.mcs); calls `callback(sim)`
        every `every` MCS; `progress` prints the MCS reached at each callback interval."""
        total = self._core.scenario_mcs if mcs is None else mcs
        interval = every if every > 0 else (max(1, total // 20) if progress else 0)

        def call():
            if progress:
                print(f"\rMCS {self.mcs}/{start + total}", end="", flush=True)
            if callback is not None and every > 0 and (self.mcs - start) % every == 0:
                callback(self)
        start = self.mcs
        self._core.run(total, interval, call if interval > 0 else None)
        if progress:
            print()

    @property
    def mcs(self) -> int:
        return self._core.mcs

    @property
    def seed(self) -> int:
        return self._core.seed

    # What to look at.
    @property
    def lattice(self) -> np.ndarray:
        """Cell id per site, (height, width), read-only view (0 = medium)."""
        return self._core.lattice

    @property
    def kinds(self) -> np.ndarray:
        """Kind index per site, (height, width), a copy; names in kind_names."""
        return self._core.kinds

    @property
    def kind_names(self) -> list[str]:
        return self._core.kind_names

    @property
    def spacing_um(self) -> float:
        return self._core.spacing_um

    def field(self, name: str) -> np.ndarray:
        """A lattice field as a read-only view: (height, width) for scalar fields
        (youngs_modulus, hydrostatic_stress, adhesion_size, chemical fields), (h, w, 3) for
        tensors (strain_tensor, stress: xx, yy, xy) and (h, w, 4) for principal strains
        (strain: ε₁, ε₂, cos, sin of ε₁'s direction). Reading stress switches its
        computation on."""
        return self._core.field(name)

    @property
    def displacement(self) -> np.ndarray | None:
        """The substrate's nodal displacement in m, (height + 1, width + 1, 2) (x, y), a
        read-only view; None without a substrate."""
        return self._core.displacement

    def field_names(self) -> list[str]:
        return self._core.field_names()

    def cells(self):
        """The cells now, one row each, with the columns of cells.csv (less mcs, time_s)."""
        return _dataframe(self._core.cell_columns())

    def measure(self, name: str) -> float:
        """A named measure of the configuration (measure_names(); `cellmatrix describe
        measures` documents them), with the context metrics.csv uses."""
        return self._core.measure(name)

    def energy(self) -> dict[str, float]:
        """H per energy term and their total."""
        return self._core.energy()

    def phases(self) -> list[str]:
        return self._core.phases()

    def resolved_scenario(self) -> str:
        """The scenario with every default filled in (TOML, as a run folder's scenario.toml)."""
        return self._core.resolved_scenario()

    def set(self, key: str, value) -> None:
        """Changes a parameter between MCS, validated as in a scenario file (ScenarioError
        otherwise): any energy.NAME key but type and the neighbourhood (the term is rebuilt),
        cpm.temperature, and a stretch's substrate.stretch_stress / stretch_angle_deg (the new
        load; solved at once when no traction re-solves it). Per-kind values take a dotted
        key: set("energy.area.lambda.cell", 2). Not saved in checkpoints (but the stretch
        load is)."""
        self._core.set(key, value)

    # Outputs and checkpoints.
    def add_output(self, type: str, out, **options) -> None:
        """Attaches an output of the output registry writing under `out` (e.g.
        add_output("frames", "run/", every=100)); the options are the [[outputs]] keys."""
        Path(out).mkdir(parents=True, exist_ok=True)
        self._core.add_output(type, str(out), options)

    def finish(self) -> None:
        """Completes every output (final CSV rows, renames of .partial files)."""
        self._core.finish()

    def save_checkpoint(self, path) -> None:
        self._core.save_checkpoint(str(path))

    def load_checkpoint(self, path, other_scenario: bool = False) -> None:
        """Restores a checkpoint of a simulation built from the same scenario (overrides
        included) and outputs; a checkpoint of another scenario is refused (RuntimeError)
        unless `other_scenario` (a state continued with other parameters, for comparisons).
        After a failed load the simulation is unusable: build a new one."""
        self._core.load_checkpoint(str(path), other_scenario)


def describe() -> list[dict]:
    """Every section and type of a scenario with its parameters (key, type, unit, bounds,
    default, doc), from the registries `cellmatrix describe` prints."""
    return _core.describe()


# ---- Run folders.

_MCS_FILE = re.compile(r"mcs_(\d+)\.(vti|png)$")


def _by_mcs(folder: Path, ext: str) -> dict[int, Path]:
    found = {}
    if folder.is_dir():
        for p in folder.iterdir():
            m = _MCS_FILE.search(p.name)
            if m and m.group(2) == ext:
                found[int(m.group(1))] = p
    return dict(sorted(found.items()))


def _read_table(path: Path):
    import pandas as pd
    return pd.read_csv(path, float_precision="round_trip") if path.exists() else None


class Run:
    """A finished run folder of `cellmatrix run` (or of a sweep)."""

    def __init__(self, path):
        self.path = Path(path)
        if not (self.path / "scenario.toml").is_file():
            raise FileNotFoundError(f"{self.path}: not a run folder (no scenario.toml)")

    @property
    def scenario(self) -> dict:
        import tomllib
        with open(self.path / "scenario.toml", "rb") as f:
            return tomllib.load(f)

    @property
    def summary(self) -> dict:
        with open(self.path / "summary.json") as f:
            return json.load(f)

    def table(self, name: str):
        """A CSV table of the run folder (cells.csv, metrics.csv, signal.csv, ...) as a
        DataFrame, None if the run has none. Numbers are parsed to the double the C++ wrote
        (round-trip), empty cells are NaN."""
        return _read_table(self.path / name)

    @property
    def cells(self):
        return self.table("cells.csv")

    @property
    def metrics(self):
        return self.table("metrics.csv")

    @property
    def frames(self) -> dict[int, Path]:
        return _by_mcs(self.path / "frames", "png")

    def _vti(self, folder: str, mcs: int | None) -> dict[str, np.ndarray]:
        files = _by_mcs(self.path / folder, "vti")
        if not files:
            raise FileNotFoundError(f"{self.path / folder}: no VTI files")
        if mcs is None:
            mcs = max(files)
        if mcs not in files:
            raise KeyError(f"no {folder} VTI at MCS {mcs} (there are {list(files)})")
        return read_vti(str(files[mcs]))

    def lattice(self, mcs: int | None = None) -> np.ndarray:
        """Cell ids per site at `mcs` (default: the last saved), from lattice/*.vti."""
        return self._vti("lattice", mcs)["cell_id"]

    def substrate(self, mcs: int | None = None) -> dict[str, np.ndarray]:
        """Every array of substrate/mcs_NNNNNN.vti (strain, stress, E, displacement)."""
        return self._vti("substrate", mcs)

    def field(self, name: str, mcs: int | None = None) -> np.ndarray:
        """A chemical field from fields/*.vti."""
        return self._vti("fields", mcs)[name]


def open_run(path) -> Run:
    return Run(path)


class Sweep:
    """A sweep folder of `cellmatrix sweep`: runs.csv (plan and status), summary.csv (one row of
    summary measures per finished run) and the run folders."""

    def __init__(self, path):
        self.path = Path(path)
        if not (self.path / "runs.csv").is_file():
            raise FileNotFoundError(f"{self.path}: not a sweep folder (no runs.csv)")

    @property
    def runs(self):
        return _read_table(self.path / "runs.csv")

    @property
    def summary(self):
        return _read_table(self.path / "summary.csv")

    def plan(self) -> list[dict]:
        """runs.csv as written: one dict per run with every value as the file's text (the
        varied values exactly as given to `--vary`, "" for an empty cell) and the run's
        folder under "dir"."""
        import csv
        with open(self.path / "runs.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        for row in rows:
            row["dir"] = self.path / "runs" / f"run_{int(row['run']):06d}"
        return rows

    def run(self, number: int) -> Run:
        return Run(self.path / "runs" / f"run_{int(number):06d}")


def open_sweep(path) -> Sweep:
    return Sweep(path)
