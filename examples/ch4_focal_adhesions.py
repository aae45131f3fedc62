"""Chapter 4: one cell spreading with focal adhesions (model M1) — the cell's area over time
and the focal-adhesion sizes at the end."""

import matplotlib.pyplot as plt
import numpy as np

import cellmatrix as cm
from _common import SCENARIOS, arguments

args = arguments(__doc__)
size, mcs = (60, 20) if args.small else (200, 1000)
sim = cm.Simulation.from_file(SCENARIOS / "ch4/m1_spreading.toml",
                              overrides={"lattice.width": size, "lattice.height": size,
                                         "init.0.area": 100 if args.small else 317}, seed=2)
areas = []
sim.run(mcs, every=max(1, mcs // 20),
        callback=lambda s: areas.append((s.mcs, s.cells().area_px.sum())))
adhesions = sim.field("adhesion_size")
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8))
left.plot(*zip(*areas), marker=".")
left.set_xlabel("MCS")
left.set_ylabel("cell area (sites)")
shown = np.where(sim.lattice > 0, adhesions, np.nan)
image = right.imshow(shown, origin="lower", cmap="viridis")
fig.colorbar(image, ax=right, label="focal-adhesion size (×100 integrins)")
right.set_title(f"adhesions at {sim.mcs} MCS")
fig.tight_layout()
fig.savefig(f"{args.out}/ch4_focal_adhesions.png", dpi=120)
print(f"area {areas[-1][1]} sites; wrote {args.out}/ch4_focal_adhesions.png")
