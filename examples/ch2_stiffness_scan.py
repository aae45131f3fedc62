"""Chapter 2: single cells on substrates of different stiffness (fig. 2.3B–D) — area and length
against E, mean ± SD over replicates, as a pandas table and a matplotlib plot."""

import matplotlib.pyplot as plt
import pandas as pd

import cellmatrix as cm
from _common import SCENARIOS, arguments

args = arguments(__doc__)
moduli = [500, 12000, 32000] if args.small else [500, 2000, 4000, 8000, 12000, 16000, 32000]
replicates, mcs = (2, 30) if args.small else (10, 500)
rows = []
for e in moduli:
    for seed in range(1, replicates + 1):
        sim = cm.Simulation.from_file(SCENARIOS / "ch2/single_cell.toml",
                                      overrides={"substrate.youngs_modulus": e}, seed=seed)
        sim.run(mcs)
        cell = sim.cells().iloc[0]
        rows.append({"E_Pa": e, "seed": seed, "area_px": cell.area_px,
                     "length_px": cell.length_px})
table = pd.DataFrame(rows).groupby("E_Pa")[["area_px", "length_px"]].agg(["mean", "std"])
print(table)
fig, ax = plt.subplots(figsize=(5, 3.5))
for name in ("area_px", "length_px"):
    scale = 0.1 if name == "area_px" else 1.0
    ax.errorbar(table.index / 1e3, table[name]["mean"] * scale, table[name]["std"] * scale,
                marker="o", capsize=3, label=name + (" / 10" if scale != 1 else ""))
ax.set_xscale("log")
ax.set_xlabel("E (kPa)")
ax.set_ylabel("sites")
ax.set_title(f"single cells after {mcs} MCS")
ax.legend()
fig.tight_layout()
fig.savefig(f"{args.out}/ch2_stiffness_scan.png", dpi=120)
print(f"wrote {args.out}/ch2_stiffness_scan.png")
