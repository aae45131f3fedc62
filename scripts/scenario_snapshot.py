#!/usr/bin/python3
"""Byte-for-byte check that a refactor changed no output: run every shipped scenario for a
few MCS with one build, again with another, and compare the run folders.

  scripts/scenario_snapshot.py run --build build --out runs/snapshot/before [--mcs 3]
                                   [--every 1] [--only ch4/durotaxis ...]
  scripts/scenario_snapshot.py compare runs/snapshot/before runs/snapshot/after
  scripts/scenario_snapshot.py record [--build build]   (rewrites tests/golden/scenario_outputs.json)
  scripts/scenario_snapshot.py check  [--build build]   (CI: `make snapshot-check`)

`run` writes OUT/<scenario path without .toml>/ for every scenarios/**/*.toml (the default
scenario is scenarios/default.toml). With --every K (default 1) every output a scenario can
write is switched on every K MCS (cells, frames, lattice/substrate/field VTIs, metrics), so
the comparison covers them all; keys a scenario cannot take are left at the file's values
(scenario.json records which were set). The Nodal scenario (ch. 5) has no MCS and runs whole.

`compare` exits 0 when both trees hold the same files with the same bytes, except that in
summary.json the wall-clock entries (keys ending in `seconds` or `_per_s`, and `wall_time_s`)
and the build's `git_hash`, and in scenario.toml its `git_hash` line, are ignored; otherwise it
lists every difference and exits 1.

`record` and `check` keep the comparison in the repo: `record` runs every scenario (3 MCS,
every output every MCS), and the VARIANTS below (solvers and schemes no shipped scenario
uses), and writes one SHA-256 per output file to the golden manifest;
`check` runs them again and compares. The digests are of the same normalised content
`compare` compares (timings and git hash dropped; the checkout's path replaced by `<repo>` and
the run folder's by `<out>`, so a fresh clone elsewhere digests alike), and a PNG is digested by
its header and decompressed pixel rows, not its zlib bytes (which a zlib update may change
without changing the image). A change of output that is meant is recorded again, in the same
commit, so the manifest's diff shows which outputs it touched.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import struct
import subprocess
import sys
import tempfile
import tomllib
import zlib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
GOLDEN = REPO / "tests" / "golden" / "scenario_outputs.json"
# Code paths no shipped scenario takes, run by `record`/`check` as extra runs under
# variants/NAME: the other substrate solvers and the implicit reaction–diffusion scheme.
VARIANTS = {
    "network_jacobi_pcg": ("ch2/network", ["substrate.solver=jacobi_pcg", "substrate.tolerance=1e-8"]),
    "m1_spreading_direct": ("ch4/m1_spreading", ["substrate.solver=direct"]),
    "branching_implicit": ("ch6/branching", ["fields.inhibitor.scheme=implicit",
                                             "fields.inhibitor.start_mcs=0"]),
    # The shipped branching field starts at MCS 100, after the snapshot's 3 MCS: this runs the
    # explicit (forward-Euler) scheme from the first MCS, on walls of both kinds.
    "branching_explicit": ("ch6/branching", ["fields.inhibitor.start_mcs=0"]),
    "branching_explicit_mirror": ("ch6/branching", ["fields.inhibitor.start_mcs=0",
                                                    "fields.inhibitor.boundary=no_flux"]),
    "branching_explicit_periodic_x": ("ch6/branching", ["fields.inhibitor.start_mcs=0",
                                                        "lattice.boundary_x=periodic"]),
    "branching_explicit_periodic_y": ("ch6/branching", ["fields.inhibitor.start_mcs=0",
                                                        "lattice.boundary_y=periodic"]),
}
OUTPUT_KEYS = ["cells_every", "frame_every", "vti_every", "substrate_vti_every",
               "field_vti_every", "metrics_every"]


def scenarios(only: list[str] | None) -> list[Path]:
    found = sorted((REPO / "scenarios").rglob("*.toml"))
    if only:
        found = [p for p in found if str(p.relative_to(REPO / "scenarios"))[:-5] in only]
    return found


def accepted(binary: Path, scenario: Path, sets: list[str]) -> bool:
    cmd = [str(binary), "validate", str(scenario)] + [a for s in sets for a in ("--set", s)]
    return subprocess.run(cmd, capture_output=True).returncode == 0


def output_sets(binary: Path, scenario: Path, every: int) -> list[str]:
    """The output cadences this scenario accepts (one key at a time: a key that needs a part
    the scenario lacks, e.g. substrate VTIs without a substrate, is left out)."""
    return [f"output.{k}={every}" for k in OUTPUT_KEYS
            if accepted(binary, scenario, [f"output.{k}={every}"])]


def runs(only: list[str] | None, variants: bool) -> list[tuple[str, Path, list[str]]]:
    """(output name, scenario file, extra --set values) of every run."""
    found = [(str(p.relative_to(REPO / "scenarios"))[:-5], p, []) for p in scenarios(only)]
    if variants:
        found += [(f"variants/{name}", REPO / "scenarios" / f"{base}.toml", sets)
                  for name, (base, sets) in VARIANTS.items()]
    return found


def run_all(args) -> int:
    binary = (REPO / args.build / "cellmatrix").resolve()
    out = Path(args.out).resolve()
    for name, scenario, variant_sets in runs(args.only, getattr(args, "variants", False)):
        with open(scenario, "rb") as f:
            whole_run = "nodal" in tomllib.load(f)  # ch. 5: minutes of model time, no MCS
        sets = [] if whole_run or args.every == 0 else output_sets(binary, scenario, args.every)
        sets = variant_sets + sets
        target = out / name
        cmd = [str(binary), "run", str(scenario), "--out", str(target), "--quiet"]
        cmd += [] if whole_run else ["--mcs", str(args.mcs)]
        cmd += [a for s in sets for a in ("--set", s)]
        print(f"{name}: {' '.join(sets) or '(as shipped)'}", flush=True)
        result = subprocess.run(cmd, capture_output=True, text=True)
        if result.returncode != 0:
            print(f"error: {name}: exit {result.returncode}\n{result.stderr}", file=sys.stderr)
            return 1
        (target / "scenario.json").write_text(json.dumps({"sets": sets}, indent=2) + "\n")
    return 0


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items()
                if not (k.endswith(("seconds", "_per_s")) or k in ("wall_time_s", "git_hash"))}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def without_build_line(text: str) -> list[str]:
    """scenario.toml less the `git_hash = ...` line of its provenance table."""
    return [line for line in text.splitlines() if not line.startswith("git_hash = ")]


def same(a: Path, b: Path) -> bool:
    if a.name == "summary.json":
        return without_timings(json.loads(a.read_text())) == \
            without_timings(json.loads(b.read_text()))
    if a.name == "scenario.toml":
        return without_build_line(a.read_text()) == without_build_line(b.read_text())
    return a.read_bytes() == b.read_bytes()


def png_pixels(data: bytes) -> bytes:
    """A PNG's IHDR chunk and its decompressed IDAT stream (the filtered pixel rows)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return data
    header, idat, at = b"", bytearray(), 8
    while at + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = body
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    return header + zlib.decompress(bytes(idat))


def normalised(path: Path, out_root: Path) -> bytes:
    """The bytes `record`/`check` digest: what `same` compares, with the checkout's and the
    run folder's paths made relative."""
    def relative(text: str) -> str:
        return text.replace(str(out_root), "<out>").replace(str(REPO), "<repo>")
    if path.name == "summary.json":
        summary = without_timings(json.loads(relative(path.read_text())))
        return json.dumps(summary, sort_keys=True).encode()
    if path.name == "scenario.toml":
        return "\n".join(without_build_line(relative(path.read_text()))).encode()
    if path.suffix == ".png":
        return png_pixels(path.read_bytes())
    return path.read_bytes()


def digests(root: Path) -> dict[str, str]:
    return {str(p.relative_to(root)): hashlib.sha256(normalised(p, root)).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def snapshot_digests(args) -> dict[str, str] | None:
    """Runs every scenario (3 MCS, every output every MCS) into a temporary folder and
    returns the digests of what they wrote, or None when a run failed."""
    work = Path(tempfile.mkdtemp(prefix="cellmatrix-snapshot-"))
    try:
        run_args = argparse.Namespace(build=args.build, out=str(work), mcs=3, every=1,
                                      only=None, variants=True)
        return digests(work) if run_all(run_args) == 0 else None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def record(args) -> int:
    found = snapshot_digests(args)
    if found is None:
        return 1
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    temporary = GOLDEN.with_suffix(".json.tmp")
    temporary.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    temporary.replace(GOLDEN)
    print(f"recorded {len(found)} output digests in {GOLDEN.relative_to(REPO)}")
    return 0


def check(args) -> int:
    expected = json.loads(GOLDEN.read_text())
    found = snapshot_digests(args)
    if found is None:
        return 1
    differences = [f"missing: {p}" for p in sorted(expected.keys() - found.keys())]
    differences += [f"new: {p}" for p in sorted(found.keys() - expected.keys())]
    differences += [f"differs: {p}" for p in sorted(expected.keys() & found.keys())
                    if expected[p] != found[p]]
    for line in differences:
        print(line)
    print(f"{len(found)} outputs of {len(runs(None, True))} runs checked against "
          f"{GOLDEN.relative_to(REPO)}: {len(differences)} differences")
    if differences:
        print("an intended change of output: scripts/scenario_snapshot.py record, and commit "
              "the manifest with the change")
    return 1 if differences else 0


def compare(args) -> int:
    a_root, b_root = Path(args.a), Path(args.b)
    a_files = {p.relative_to(a_root) for p in a_root.rglob("*") if p.is_file()}
    b_files = {p.relative_to(b_root) for p in b_root.rglob("*") if p.is_file()}
    differences = [f"only in {a_root}: {p}" for p in sorted(a_files - b_files)]
    differences += [f"only in {b_root}: {p}" for p in sorted(b_files - a_files)]
    differences += [f"differs: {p}" for p in sorted(a_files & b_files)
                    if not same(a_root / p, b_root / p)]
    for line in differences:
        print(line)
    print(f"{len(a_files & b_files)} files compared, {len(differences)} differences")
    return 1 if differences else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run every shipped scenario for a few MCS")
    run.add_argument("--build", default="build")
    run.add_argument("--out", required=True)
    run.add_argument("--mcs", type=int, default=3)
    run.add_argument("--every", type=int, default=1,
                     help="MCS between outputs of every kind (0: as the scenarios ship)")
    run.add_argument("--only", nargs="*", help="scenario names, e.g. ch4/durotaxis")
    cmp = sub.add_parser("compare", help="compare two snapshots")
    cmp.add_argument("a")
    cmp.add_argument("b")
    for name, text in (("record", "rewrite the golden manifest of output digests"),
                       ("check", "compare every scenario's outputs with the golden manifest")):
        sub.add_parser(name, help=text).add_argument("--build", default="build")
    args = parser.parse_args()
    commands = {"run": run_all, "compare": compare, "record": record, "check": check}
    return commands[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
