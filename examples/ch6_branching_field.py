"""Chapter 6: a tissue that branches under its own chemoinhibitor — the cells and the
inhibitor field they secrete (eq. 6.10), and the compactness as the branches form."""

import matplotlib.pyplot as plt

import cellmatrix as cm
from _common import SCENARIOS, arguments

args = arguments(__doc__)
size, cells, mcs = (80, 40, 30) if args.small else (450, 1000, 3000)
sim = cm.Simulation.from_file(SCENARIOS / "ch6/branching.toml",
                              overrides={"lattice.width": size, "lattice.height": size,
                                         "init.0.count": cells,
                                         "fields.inhibitor.start_mcs": 0}, seed=3)
series = []
sim.run(mcs, every=max(1, mcs // 10),
        callback=lambda s: series.append((s.mcs, s.measure("compactness"))))
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4))
image = left.imshow(sim.field("inhibitor"), origin="lower", cmap="Greys")
left.contour(sim.lattice > 0, levels=[0.5], colors="tab:red", linewidths=0.6, origin="lower")
fig.colorbar(image, ax=left, label="inhibitor (concentration)")
left.set_title(f"MCS {sim.mcs}")
right.plot(*zip(*series), marker="o")
right.set_xlabel("MCS")
right.set_ylabel("compactness (eq. 6.12)")
fig.tight_layout()
fig.savefig(f"{args.out}/ch6_branching_field.png", dpi=120)
print(f"compactness {series[-1][1]:.3f}; wrote {args.out}/ch6_branching_field.png")
