"""The Python API against the C++ library and the CLI (run by ctest as python_api; needs the
build tree on PYTHONPATH and CELLMATRIX_BINARY, which ctest sets)."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cellmatrix as cm

SOURCE = Path(os.environ.get("CELLMATRIX_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("CELLMATRIX_BINARY", str(SOURCE / "build" / "cellmatrix"))
SORTING = SOURCE / "scenarios" / "cpm" / "cell_sorting.toml"
NETWORK = SOURCE / "scenarios" / "ch2" / "network.toml"
SMALL_SORTING = {"lattice.width": 40, "lattice.height": 40, "init.0.count": 12}
SMALL_NETWORK = {"lattice.width": 40, "lattice.height": 40}


def test_lattice_is_a_read_only_view_that_follows_the_simulation():
    sim = cm.Simulation.from_file(SORTING, overrides=SMALL_SORTING, seed=5)
    ids = sim.lattice
    assert ids.shape == (40, 40) and ids.dtype == np.uint32
    assert not ids.flags.writeable
    with pytest.raises(ValueError):
        ids[0, 0] = 1
    before = ids.copy()
    sim.step(5)
    assert sim.mcs == 5
    assert not np.array_equal(before, ids)  # the view shows the new configuration
    cells = sim.cells()
    assert list(cells.columns) == ["cell", "kind", "area_px", "perimeter_px", "centroid_x_px",
                                   "centroid_y_px", "length_px", "eccentricity",
                                   "orientation_deg"]
    # The table and the lattice agree: every cell's area is its count of sites.
    counts = np.bincount(ids.ravel(), minlength=int(cells["cell"].max()) + 1)
    assert (counts[cells["cell"].to_numpy()] == cells["area_px"].to_numpy()).all()
    kinds = sim.kinds
    assert set(np.unique(kinds)) <= set(range(len(sim.kind_names)))


def test_same_seed_same_numbers_as_the_cli(tmp_path):
    sets = {**SMALL_SORTING, "output.cells_every": 5, "output.frame_every": 0}
    args = [BINARY, "run", str(SORTING), "--quiet", "--mcs", "20", "--seed", "9",
            "--out", str(tmp_path / "cli")]
    for key, value in sets.items():
        args += ["--set", f"{key}={value}"]
    subprocess.run(args, check=True)
    sim = cm.Simulation.from_file(SORTING, overrides=sets, seed=9)
    sim.add_output("cells", tmp_path / "py", every=5)
    sim.run(20)
    sim.finish()
    assert (tmp_path / "py" / "cells.csv").read_bytes() == \
        (tmp_path / "cli" / "cells.csv").read_bytes()
    run = cm.open_run(tmp_path / "cli")
    sweep_args = [BINARY, "sweep", str(SORTING), "--vary", "cpm.temperature=2,4",
                  "--mcs", "4", "--jobs", "1", "--quiet", "--out", str(tmp_path / "sweep")]
    for key, value in SMALL_SORTING.items():
        sweep_args += ["--set", f"{key}={value}"]
    subprocess.run(sweep_args, check=True)
    sweep = cm.open_sweep(tmp_path / "sweep")
    assert list(sweep.runs["status"]) == ["done", "done"]
    assert len(sweep.summary) == 2 and sweep.run(1).cells["mcs"].max() == 4
    assert run.cells["mcs"].max() == 20
    assert run.scenario["simulation"]["seed"] == 9
    # The plan keeps the varied values as typed ("2", not 2.0) and names each run's folder.
    plan = sweep.plan()
    assert [r["cpm.temperature"] for r in plan] == ["2", "4"]
    assert plan[1]["dir"] == tmp_path / "sweep" / "runs" / "run_000001"
    # Tables parse each number to the double the C++ wrote (its shortest round-trip text).
    text = (tmp_path / "cli" / "cells.csv").read_text().splitlines()
    header = text[0].split(",")
    column = header.index("eccentricity")
    written = [float(line.split(",")[column]) for line in text[1:]]
    assert run.cells["eccentricity"].tolist() == written


def test_fields_measures_and_energies_of_a_substrate_scenario():
    sim = cm.Simulation.from_file(NETWORK, overrides=SMALL_NETWORK, seed=2)
    sim.step(3)
    e = sim.field("youngs_modulus")
    assert e.shape == (40, 40) and np.all(e == e[0, 0]) and e[0, 0] > 0
    strain = sim.field("strain")
    assert strain.shape == (40, 40, 4)
    assert np.all(strain[..., 0] >= strain[..., 1])  # ε₁ ≥ ε₂
    assert np.allclose(strain[..., 2] ** 2 + strain[..., 3] ** 2, 1.0)
    stress = sim.field("hydrostatic_stress")  # a reader: computed from now on
    assert np.all(stress >= 0)
    assert "strain_tensor" in sim.field_names()
    with pytest.raises(KeyError, match="did you mean 'strain'"):
        sim.field("strian")
    energy = sim.energy()
    assert abs(energy["total"] - sum(v for k, v in energy.items() if k != "total")) < 1e-9
    count = sim.measure("cell_count")
    assert count == len(sim.cells())
    with pytest.raises(KeyError, match="compactness"):
        sim.measure("compactnes")
    assert set(cm.measure_names()) >= {"compactness", "order_parameter", "contact_pairs"}


def test_displacement_and_the_gil_is_released_while_stepping():
    import threading
    import time
    sim = cm.Simulation.from_file(NETWORK, overrides={"lattice.width": 60, "lattice.height": 60},
                                  seed=1)
    u = sim.displacement
    assert u.shape == (61, 61, 2) and not u.flags.writeable
    ticks = []
    worker = threading.Thread(target=lambda: sim.run(60))
    worker.start()
    while worker.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    assert sim.mcs == 60
    assert np.abs(u).max() > 0  # the view shows the solved displacement
    # With the GIL held through the C++ steps this thread could not run until they ended:
    # at 1 ms per tick, a run of ~0.1 s or more gives tens of ticks.
    assert len(ticks) > 10, len(ticks)


def test_from_dict_validates_like_a_file():
    scenario = {
        "simulation": {"seed": 4, "mcs": 3},
        "lattice": {"width": 30, "height": 30},
        "kinds": [{"name": "cell", "target_area": 20}],
        "energy": {"adhesion": {"J": {"cell:medium": 8, "cell:cell": 4}},
                   "area": {"type": "area_absolute", "lambda": {"cell": 1}}},
        "init": [{"type": "scatter", "kind": "cell", "count": 5, "seed_area": 4}],
    }
    sim = cm.Simulation.from_dict(scenario)
    sim.run()
    assert sim.mcs == 3 and len(sim.cells()) == 5
    bad = dict(scenario, cpm={"temprature": 2})
    with pytest.raises(cm.ScenarioError) as error:
        cm.Simulation.from_dict(bad)
    assert error.value.key == "cpm.temprature"
    assert "did you mean 'cpm.temperature'" in str(error.value)
    with pytest.raises(cm.ScenarioError) as error:
        cm.Simulation.from_file(SORTING, overrides={"cpm.temperature": -1})
    assert error.value.key == "cpm.temperature" and error.value.file == "--set"


def test_callbacks_between_mcs_and_checkpoints_resume_bit_identically(tmp_path):
    seen = []
    sim = cm.Simulation.from_file(SORTING, overrides=SMALL_SORTING, seed=11)
    sim.run(10, every=5, callback=lambda s: seen.append((s.mcs, s.lattice.copy())))
    assert [m for m, _ in seen] == [5, 10]
    sim.save_checkpoint(tmp_path / "at10.bin")
    sim.run(10)
    straight = sim.lattice.copy()
    again = cm.Simulation.from_file(SORTING, overrides=SMALL_SORTING, seed=11)
    again.load_checkpoint(tmp_path / "at10.bin")
    assert again.mcs == 10 and np.array_equal(again.lattice, seen[1][1])
    again.run(10)
    assert np.array_equal(again.lattice, straight)


def test_version_is_the_cli_s():
    cli = subprocess.run([BINARY, "--version"], check=True, capture_output=True, text=True)
    assert cli.stdout.split()[0] == cm.__version__


def test_describe_lists_sections_with_units():
    entries = cm.describe()
    sections = {e["section"] for e in entries}
    assert {"simulation", "lattice", "substrate", "adhesions", "fields", "outputs"} <= sections
    temperature = next(p for e in entries if e["section"] == "cpm" for p in e["params"]
                       if p["key"] == "temperature")
    assert temperature["type"] == "real" and temperature["min"] == 0


def test_open_run_reads_the_vti_frames(tmp_path):
    args = [BINARY, "run", str(SORTING), "--quiet", "--mcs", "4", "--out", str(tmp_path / "r"),
            "--set", "output.vti_every=2", "--set", "output.frame_every=2"]
    for key, value in SMALL_SORTING.items():
        args += ["--set", f"{key}={value}"]
    subprocess.run(args, check=True)
    run = cm.open_run(tmp_path / "r")
    assert sorted(run.frames) == [0, 2, 4]
    ids = run.lattice(4)
    assert ids.shape == (40, 40)
    sim = cm.Simulation.from_file(tmp_path / "r" / "scenario.toml")
    sim.run(4)
    assert np.array_equal(ids, sim.lattice)  # the saved frame is the simulation's state
    # The frames are a ParaView series, zlib-compressed by default.
    assert "vtkZLibDataCompressor" in (tmp_path / "r" / "lattice" / "mcs_000004.vti").read_text()
    pvd = (tmp_path / "r" / "lattice.pvd").read_text()
    assert [f'timestep="{m}"' in pvd for m in (0, 2, 4)] == [True] * 3


def test_the_substrate_vti_has_the_nodal_displacement_as_3d_point_data(tmp_path):
    args = [BINARY, "run", str(NETWORK), "--quiet", "--mcs", "2", "--out", str(tmp_path / "n"),
            "--set", "output.substrate_vti_every=2", "--set", "output.frame_every=0"]
    for key, value in SMALL_NETWORK.items():
        args += ["--set", f"{key}={value}"]
    subprocess.run(args, check=True)
    arrays = cm.open_run(tmp_path / "n").substrate(2)
    u = arrays["displacement_um"]
    assert u.shape == (41, 41, 3) and np.all(u[:, :, 2] == 0)
    sim = cm.Simulation.from_file(tmp_path / "n" / "scenario.toml")
    sim.run(2)
    # The saved nodal displacement is the simulation's (m → µm), node for node.
    assert np.array_equal(u[:, :, :2], sim.displacement * 1e6)
    assert arrays["strain_xx_yy_xy"].shape == (40, 40, 3)


def test_a_parameter_set_between_mcs_acts_as_if_it_had_been_there(tmp_path):
    # Ten MCS at λ_area = 1 and T = default, then λ = 3 and T = 4 for ten more, equal bit for
    # bit to a simulation built with λ = 3 and T = 4 that resumes from the first one's MCS 10.
    sim = cm.Simulation.from_file(SORTING, overrides=SMALL_SORTING, seed=13)
    sim.run(10)
    sim.save_checkpoint(tmp_path / "at10.bin")
    sim.set("energy.area.lambda", 3.0)
    sim.set("cpm.temperature", 4)
    sim.run(10)
    built = cm.Simulation.from_file(SORTING, overrides={**SMALL_SORTING, "energy.area.lambda": 3,
                                                        "cpm.temperature": 4}, seed=13)
    with pytest.raises(RuntimeError, match="another scenario"):
        cm.Simulation.from_file(SORTING, overrides={**SMALL_SORTING, "energy.area.lambda": 3},
                                seed=13).load_checkpoint(tmp_path / "at10.bin")
    built.load_checkpoint(tmp_path / "at10.bin", other_scenario=True)
    built.run(10)
    assert np.array_equal(sim.lattice, built.lattice)
    assert "lambda = 3.0" in sim.resolved_scenario()


def test_a_stretch_set_between_mcs_is_solved_at_once():
    static = SOURCE / "scenarios" / "ch2" / "static_strain.toml"
    # The direct solver: exact, so the re-solve after set() equals a fresh solve bit for bit
    # (the default multigrid starts from the last displacement and stops at its tolerance).
    small = {"lattice.width": 30, "lattice.height": 30, "substrate.solver": "direct"}
    sim = cm.Simulation.from_file(static, overrides=small, seed=1)
    before = sim.field("strain")[..., 0].copy()
    sim.set("substrate.stretch_stress", 1000)
    doubled = cm.Simulation.from_file(static, overrides={**small, "substrate.stretch_stress": 1000},
                                      seed=1)
    assert np.array_equal(sim.field("strain"), doubled.field("strain"))
    # linear elasticity: twice the stress, twice the strain (1e-9: the solver's round-off)
    assert np.allclose(sim.field("strain")[..., 0], 2 * before, rtol=1e-9, atol=1e-15)


def test_a_cyclic_stretch_runs_from_python_and_refuses_a_new_static_stress():
    static = SOURCE / "scenarios" / "ch2" / "static_strain.toml"
    cyclic = {"lattice.width": 30, "lattice.height": 30, "substrate.solver": "direct",
              "substrate.stretch_cyclic_stress": 500, "substrate.stretch_period_mcs": 4}
    sim = cm.Simulation.from_file(static, overrides=cyclic, seed=1)
    sim.run(2)  # MCS 0 and 1: s = 500 + 500·(1 − cos(π/2))/2 = 750 Pa at MCS 1
    static_750 = cm.Simulation.from_file(
        static, overrides={"lattice.width": 30, "lattice.height": 30, "substrate.solver": "direct",
                           "substrate.stretch_stress": 750}, seed=1)
    # no traction: a uniform strain, s/E; rtol 1e-6 is far above the direct solver's round-off
    # and far below the 1.5× between consecutive MCS
    assert np.allclose(sim.field("strain")[2, 2], static_750.field("strain")[2, 2], rtol=1e-6)
    with pytest.raises(cm.ScenarioError, match="cyclic stretch"):
        sim.set("substrate.stretch_stress", 1000)


def test_chapter7_models_from_python_growth_memory_remodelling_release():
    ch7 = SOURCE / "scenarios" / "ch7"
    small = {"lattice.width": 60, "lattice.height": 60, "init.0.count": 12,
             "output.frame_every": 0, "output.field_vti_every": 0}
    # Growth and division: new cells appear in the cell table and on the lattice.
    growing = cm.Simulation.from_file(ch7 / "branching_proliferation.toml", seed=2, overrides={
        **small, "proliferation.growth_rate": 2, "proliferation.division_area": 60})
    before = len(growing.cells())
    growing.run(40)
    assert len(growing.cells()) > before
    assert growing.lattice.max() == len(growing.cells())
    # Stress-released TGF-β: the latent pool is a field that the matrix stress drains.
    released = cm.Simulation.from_file(ch7 / "tgfb_branching.toml", seed=2, overrides={
        **small, "fields.tgfb.start_mcs": 0})
    released.run(10)
    assert "tgfb_latent" in released.field_names()
    assert released.field("tgfb_latent").min() < 1.0 and released.field("tgfb").max() > 0.0
    # Remodelling: the matrix density is a field, its mean kept.
    remodelled = cm.Simulation.from_file(ch7 / "remodelling_network.toml", seed=2, overrides={
        "lattice.width": 48, "lattice.height": 48, "output.frame_every": 0})
    remodelled.run(20)
    density = remodelled.field("matrix_density")
    assert abs(density.mean() - 1.0) < 1e-9 and density.max() > 1.0


def test_a_stiffening_matrix_from_python_strains_less_than_the_linear_one():
    static = SOURCE / "scenarios" / "ch2" / "static_strain.toml"
    plate = {"lattice.width": 20, "lattice.height": 20, "substrate.solver": "direct",
             "substrate.stretch_stress": 1000}  # a linear strain σ/E of 0.1 at 10 kPa
    linear = cm.Simulation.from_file(static, overrides=plate, seed=1)
    stiff = cm.Simulation.from_file(static, overrides={**plate,
                                                       "substrate.material": "power_stiffening"},
                                    seed=1)
    linear.run(1)
    stiff.run(1)
    # The power law doubles its secant modulus at |ε| = ε_st = 0.1: well below the linear strain
    # (the analytic homogeneous solution is ≈ 0.06; the C++ tests check it to 1e-7).
    assert stiff.field("strain")[10, 10][0] < 0.8 * linear.field("strain")[10, 10][0]
    assert stiff.field("strain")[10, 10][0] > 0.02


def test_setting_what_cannot_change_or_a_bad_value_is_a_scenario_error():
    sim = cm.Simulation.from_file(SORTING, overrides=SMALL_SORTING, seed=1)
    with pytest.raises(cm.ScenarioError) as error:
        sim.set("lattice.width", 50)
    assert error.value.key == "lattice.width" and "cannot change during a run" in str(error.value)
    with pytest.raises(cm.ScenarioError) as error:
        sim.set("cpm.temperature", -1)
    assert error.value.key == "cpm.temperature"
    with pytest.raises(cm.ScenarioError):
        sim.set("energy.area.lambada", 1)
    # A value that only the term's factory refuses (a kind that does not exist) leaves every
    # term as it was.
    energy = sim.energy()
    with pytest.raises(cm.ScenarioError):
        sim.set("energy.area.lambda.nosuchkind", 2)
    assert sim.energy() == energy
    sim.step(2)
    assert sim.mcs == 2


def test_numpy_scalars_are_scenario_values_and_other_threads_wait():
    import threading
    sim = cm.Simulation.from_file(SORTING, overrides={"lattice.width": np.int64(40),
                                                      "lattice.height": 40,
                                                      "init.0.count": 12,
                                                      "cpm.temperature": np.float32(8.0)},
                                  seed=np.uint8(3))
    assert sim.seed == 3 and "temperature = 8.0" in sim.resolved_scenario()
    with pytest.raises(cm.ScenarioError, match="64 bits"):
        cm.Simulation.from_dict({"simulation": {"seed": 2 ** 70}})
    errors = []
    worker = threading.Thread(target=lambda: sim.run(400))
    worker.start()
    while worker.is_alive():
        try:
            sim.set("cpm.temperature", 3)
        except RuntimeError as e:
            errors.append(str(e))
            break
    worker.join()
    assert errors and "another thread" in errors[0]
