"""scripts/figures/reproduce.py picks catalogue rows by the names people type: a row's key, a
figure inside a row's range and a panel of a figure (the aliases `make figure FIG=...` passes)."""
import os
import subprocess
import sys
from pathlib import Path

SOURCE = Path(os.environ.get("CELLMATRIX_SOURCE_DIR", Path(__file__).resolve().parents[2]))
REPRODUCE = SOURCE / "scripts" / "figures" / "reproduce.py"


def listed(*names):
    done = subprocess.run([sys.executable, str(REPRODUCE), *names, "--list"],
                          capture_output=True, text=True, timeout=60)
    return done.returncode, [line.split("\t")[0] for line in done.stdout.splitlines()], done.stderr


def test_a_figure_inside_a_range_and_a_panel_find_their_rows():
    rc, keys, err = listed("3.4", "2.4B", "4.2")
    assert rc == 0, err
    assert keys == ["3.3–3.5", "2.4", "4.2"]


def test_a_row_named_twice_is_chosen_once():
    rc, keys, err = listed("3.3-3.5", "3.4", "3.3")
    assert rc == 0, err
    assert keys == ["3.3–3.5"]


def test_an_unknown_figure_is_an_error_naming_it():
    rc, keys, err = listed("9.9")
    assert rc == 2 and keys == []
    assert "unknown figure(s) 9.9" in err


def test_a_re_aggregated_row_keeps_the_wall_time_and_jobs_of_the_run_that_computed_it(tmp_path):
    sys.path.insert(0, str(SOURCE / "scripts" / "figures"))
    try:
        from figlib import Context, reproduction_wall_time
    finally:
        sys.path.pop(0)
    (tmp_path / "result.json").write_text('{"reproduction_wall_time_s": 2433.0, "jobs": 1}\n')
    fresh = Context(binary=Path("cellmatrix"), out=tmp_path, size="quick", jobs=2, new_runs=6)
    assert reproduction_wall_time(fresh, 12.5) == (12.5, 2)
    reaggregated = Context(binary=Path("cellmatrix"), out=tmp_path, size="quick", jobs=2,
                           reused_runs=6)
    assert reproduction_wall_time(reaggregated, 3.0) == (2433.0, 1)
    resumed = Context(binary=Path("cellmatrix"), out=tmp_path, size="quick", jobs=2,
                      reused_runs=3, new_runs=3)
    assert reproduction_wall_time(resumed, 99.0) == (None, None)
