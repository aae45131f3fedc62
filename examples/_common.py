"""Shared set-up of the examples: where the scenarios are, a headless matplotlib, --small."""

import argparse
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files, no display

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = Path(os.environ.get("CELLMATRIX_SCENARIOS", REPO / "scenarios"))


def arguments(description: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--small", action="store_true",
                        help="a tiny version that runs in seconds (the test suite uses it)")
    parser.add_argument("--out", default="runs/examples", help="folder for the figure")
    args = parser.parse_args()
    Path(args.out).mkdir(parents=True, exist_ok=True)
    return args
