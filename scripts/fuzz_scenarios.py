#!/usr/bin/python3
"""Mutation fuzzer over the shipped scenarios (issue 15): hostile scenario files must be bad
input or a run, never a crash, a hang, a message without a location, or a run folder left
behind by bad input.

  scripts/fuzz_scenarios.py --build build --count 300 --seed 1          (make test: fuzz_scenarios)
  scripts/fuzz_scenarios.py --build build --seconds 3600 --seed 7       (make fuzz)

Each mutant is one scenarios/**/*.toml with one mutation (MUTATIONS below: a number set to an
extreme, a value of the wrong type, a key renamed, a line deleted or doubled, a section
header broken, the file truncated, bytes inserted, ...), drawn from a random.Random(seed) so a
count and a seed always make the same mutants. Every mutant goes through `cellmatrix validate`
and, for the small scenarios (SMALL below), `cellmatrix run --mcs 2` into a fresh folder, each
under a timeout, with --max-memory 2G so that no mutant can take the machine's memory.

A mutant passes when:
  - the command exits 0 (accepted), 2 (bad input) or, for `run` only, 1 (a failure of the run
    itself, e.g. a substrate solve that does not converge); never by a signal or the timeout;
  - exit 2 prints exactly one `error: ` line naming the file and a line (`FILE:LINE: `), the
    file alone (`FILE: `, for a file-level problem), or `--set: `;
  - a `run` that exits 2 leaves no run folder.
Failures are printed with the mutant's file kept under --keep (default runs/fuzz/failures) and
the script exits 1; it prints `fuzz: N mutants, M passed, K seconds` at the end.
"""

from __future__ import annotations

import argparse
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# Scenarios that also run 2 MCS per mutant (small lattices: a second or less each).
SMALL = {"cpm/cell_sorting", "ch2/single_cell", "ch2/cell_pair", "ch2/static_strain",
         "ch3/single_cell_stretch", "ch3/cell_pair_stretch", "ch5/nodal"}
TIMEOUT_S = 60

EXTREMES = ["0", "-1", "1e308", "-1e308", "inf", "-inf", "nan", "4294967296", "4294967297",
            "9223372036854775807", "-9223372036854775808", "1e-320", "0.5", "2147483648",
            "100000", "46000", "1e9", "-0.0"]
WRONG_TYPES = ['"text"', "true", "[1, 2]", "{a = 1}", "[]", '""', "1979-05-27", '"../../etc/passwd"',
               '"/dev/zero"', '"' + "x" * 5000 + '"']
KEY_LINE = re.compile(r"^(\s*)([A-Za-z_][A-Za-z0-9_.\"-]*)(\s*=\s*)(.*?)(\s*(#.*)?)$")


def value_lines(lines):
    return [i for i, line in enumerate(lines) if KEY_LINE.match(line) and not line.lstrip().startswith("#")]


def set_value(lines, rng, values):
    candidates = value_lines(lines)
    if not candidates:
        return lines
    i = rng.choice(candidates)
    m = KEY_LINE.match(lines[i])
    lines[i] = f"{m.group(1)}{m.group(2)}{m.group(3)}{rng.choice(values)}"
    return lines


def mutate_number(lines, rng):
    return set_value(lines, rng, EXTREMES)


def mutate_type(lines, rng):
    return set_value(lines, rng, WRONG_TYPES)


def rename_key(lines, rng):
    candidates = value_lines(lines)
    if candidates:
        i = rng.choice(candidates)
        m = KEY_LINE.match(lines[i])
        key = m.group(2)
        j = rng.randrange(len(key))
        typo = key[:j] + rng.choice("abcxyz_") + key[j + 1:]
        lines[i] = lines[i].replace(key, typo, 1)
    return lines


def delete_line(lines, rng):
    if lines:
        del lines[rng.randrange(len(lines))]
    return lines


def duplicate_line(lines, rng):
    if lines:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    return lines


def break_header(lines, rng):
    headers = [i for i, line in enumerate(lines) if line.startswith("[")]
    if headers:
        i = rng.choice(headers)
        lines[i] = rng.choice([lines[i].rstrip("]"), "[" + lines[i], lines[i].replace("[", "[x", 1),
                               "[[" + lines[i].strip("[]") + "]]", "[]"])
    return lines


def truncate(lines, rng):
    text = "\n".join(lines)
    return text[: rng.randrange(len(text) + 1)].split("\n")


def insert_bytes(lines, rng):
    text = "\n".join(lines)
    at = rng.randrange(len(text) + 1)
    junk = "".join(chr(rng.choice([0, 1, 7, 27, 0x7f, 0xe9, 0x2028, 0xfffd, ord('"'), ord("="),
                                   ord("["), ord("\\")])) for _ in range(rng.randint(1, 8)))
    return (text[:at] + junk + text[at:]).split("\n")


def drop_section(lines, rng):
    headers = [i for i, line in enumerate(lines) if line.startswith("[")]
    if not headers:
        return lines
    start = rng.choice(headers)
    end = next((i for i in headers if i > start), len(lines))
    return lines[:start] + lines[end:]


def add_unknown(lines, rng):
    lines.insert(rng.randrange(len(lines) + 1), rng.choice(
        ["bogus = 1", "[bogus]", "[[bogus]]", "[energy.bogus]", "type = \"bogus\"",
         "[fields.x]", "[[init]]\ntype = \"scatter\"", "[substrate]", "[traction]\ntype = \"fma\""]))
    return lines


def array_mutation(lines, rng):
    arrays = [i for i in value_lines(lines) if KEY_LINE.match(lines[i]).group(4).startswith(("[", "{"))]
    if not arrays:
        return mutate_number(lines, rng)
    i = rng.choice(arrays)
    m = KEY_LINE.match(lines[i])
    lines[i] = f"{m.group(1)}{m.group(2)}{m.group(3)}" + rng.choice(
        ["[]", "[1e308, -1e308]", "[nan]", "{}", '{"a:b" = 1}', '{medium = 1}', "[" + "1," * 300 + "1]",
         '["compactness", "compactness"]', '[[1]]'])
    return lines


MUTATIONS = [mutate_number, mutate_number, mutate_number, mutate_type, mutate_type, rename_key,
             delete_line, duplicate_line, break_header, truncate, insert_bytes, drop_section,
             add_unknown, array_mutation]


def scenarios():
    return sorted(p for p in (REPO / "scenarios").rglob("*.toml"))


def located(err: str, file: str) -> bool:
    lines = [line for line in err.split("\n") if line.strip()]
    if len(lines) != 1 or not lines[0].startswith("error: "):
        return False
    rest = lines[0][len("error: "):]
    # The mutant or a file it names (an init image, a modulus file), with a line or not.
    return rest.startswith("--set: ") or re.match(r"^[^\s:][^:]*:(\d+:)? ", rest) is not None


def check(binary: Path, mutant: Path, name: str, work: Path) -> list[str]:
    problems = []
    commands = [["validate", str(mutant), "--max-memory", "2G"]]
    out = work / "run"
    if name in SMALL:
        # The Nodal model (ch. 5) has no MCS: it runs its (short) simulated time whole.
        length = [] if name == "ch5/nodal" else ["--mcs", "2"]
        commands.append(["run", str(mutant), "--quiet", *length, "--max-memory", "2G",
                         "--out", str(out)])
    for args in commands:
        shutil.rmtree(out, ignore_errors=True)
        try:
            done = subprocess.run([str(binary), *args], capture_output=True, text=True,
                                  errors="replace", timeout=TIMEOUT_S, cwd=work)
        except subprocess.TimeoutExpired:
            problems.append(f"{args[0]}: no answer in {TIMEOUT_S} s (a hang)")
            continue
        allowed = {0, 2} | ({1} if args[0] == "run" else set())
        if done.returncode < 0 or done.returncode not in allowed:
            problems.append(f"{args[0]}: exit {done.returncode}: {done.stderr.strip()[-300:]}")
        elif done.returncode == 2 and not located(done.stderr, str(mutant)):
            problems.append(f"{args[0]}: bad input without one located line: {done.stderr[-300:]!r}")
        if args[0] == "run" and done.returncode == 2 and out.exists():
            problems.append("run: bad input left a run folder")
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--count", type=int, default=300, help="mutants (with --seconds: at most)")
    parser.add_argument("--seconds", type=float, default=0, help="run for this long instead")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--keep", default="runs/fuzz/failures")
    args = parser.parse_args()
    binary = (REPO / args.build / "cellmatrix").resolve()
    if not binary.exists():
        parser.error(f"{binary} not found: build first")
    rng = random.Random(args.seed)
    files = scenarios()
    started = time.time()
    count = args.count if args.seconds <= 0 else 10**9
    failures = 0
    done = 0
    with tempfile.TemporaryDirectory(prefix="cellmatrix_fuzz_") as scratch:
        work = Path(scratch)
        # Mutants live in a copy of scenarios/ (with any input files a scenario names beside
        # it), never in the checkout, where tests that list the scenarios would see them.
        copy = work / "scenarios"
        shutil.copytree(REPO / "scenarios", copy)
        for n in range(count):
            if args.seconds > 0 and time.time() - started > args.seconds:
                break
            source = rng.choice(files)
            name = str(source.relative_to(REPO / "scenarios").with_suffix(""))
            mutation = rng.choice(MUTATIONS)
            lines = source.read_text().split("\n")
            text = "\n".join(mutation(lines, rng))
            # In the copy of the scenario's folder, so relative input files resolve as they do.
            mutant = copy / source.parent.relative_to(REPO / "scenarios") / f"fuzz_{n}.toml"
            mutant.write_text(text, errors="replace")
            try:
                problems = check(binary, mutant, name, work)
            finally:
                kept = mutant.read_text(errors="replace")
                mutant.unlink()
            done += 1
            if problems:
                failures += 1
                keep = REPO / args.keep
                keep.mkdir(parents=True, exist_ok=True)
                path = keep / f"{name.replace('/', '_')}_{args.seed}_{n}_{mutation.__name__}.toml"
                path.write_text(kept, errors="replace")
                print(f"FAIL {path.relative_to(REPO)} ({mutation.__name__} of {name}):")
                for p in problems:
                    print("   ", p)
    print(f"fuzz: {done} mutants, {done - failures} passed, {time.time() - started:.0f} seconds")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
