"""Chapter 2: a network of cells pulling on a 10 kPa substrate — the cells and the largest
principal strain ε₁ they cause, straight from the simulation's memory (NumPy views)."""

import matplotlib.pyplot as plt
import numpy as np

import cellmatrix as cm
from _common import SCENARIOS, arguments

args = arguments(__doc__)
size, mcs = (60, 20) if args.small else (300, 500)
sim = cm.Simulation.from_file(SCENARIOS / "ch2/network.toml",
                              overrides={"lattice.width": size, "lattice.height": size}, seed=1)
sim.run(mcs, every=max(1, mcs // 5),
        callback=lambda s: print(f"MCS {s.mcs}: compactness {s.measure('compactness'):.3f}"))
ids = sim.lattice
strain = sim.field("strain")[..., 0]  # ε₁
edges = np.zeros_like(ids, dtype=bool)
edges[:, 1:] |= ids[:, 1:] != ids[:, :-1]
edges[1:, :] |= ids[1:, :] != ids[:-1, :]
fig, ax = plt.subplots(figsize=(5, 4.5))
image = ax.imshow(strain, cmap="magma", origin="lower")
ax.contour(edges, levels=[0.5], colors="white", linewidths=0.4, origin="lower")
fig.colorbar(image, ax=ax, label="principal strain ε₁")
ax.set_title(f"network at {sim.mcs} MCS, {len(sim.cells())} cells")
fig.tight_layout()
fig.savefig(f"{args.out}/ch2_network_strain.png", dpi=120)
print(f"wrote {args.out}/ch2_network_strain.png")
