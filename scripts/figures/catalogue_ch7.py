"""Chapter 7 rows (issue 17): models the thesis's discussion asks for, run as predictions.

These rows are not reproductions: the thesis has no figure to match. Each states what was
measured (ensemble mean ± SD, n runs) and one check fixed before the runs, derived from the
model's structure or from the thesis's own words, that the ensemble could fail:

* 7.1 (scenarios/ch7/fa_network.toml): the ch. 4 model M2 with many cells (fig. 7.1: "our
  focal adhesion model can already reproduce vascular network formation"). Measured as fig.
  2.5 is, against stiffness. Check (fig. 2.5's criterion): an intermediate stiffness has a
  lower compactness and a longer skeleton than both ends, each by Welch z > 2.
* 7.cyclic (scenarios/ch7/cyclic_stretch.toml): cell orientation under cyclic uniaxial stretch.
  Model M2 of ch. 4 senses the matrix only through the hydrostatic stress (eq. 4.12-4.13),
  which a uniform stretch shifts by the same σ/2 everywhere: it has no orientational cue, so
  by the square lattice's symmetry its orientation order S = <cos 2(θ − θ_stretch)> has mean
  0 under any stretch. Check: |S| ≤ 2.8 standard errors at every condition (Bonferroni over
  up to 12 conditions at 5 %). The ch. 3 model (strain-stiffening durotaxis, eq. 3.2) feels
  the instantaneous strain with no memory; static stretch aligns it along the stretch
  (fig. 3.1), so under a cyclic one it should align along the stretch at every period. Check:
  S > 0 by Welch z > 2 at every period. Experiments align perpendicular to cyclic stretch.
* 7.viscous (scenarios/ch7/viscoelastic_network.toml): the fig. 2.5 network at E = 10 kPa on
  a Zener substrate (relaxed modulus E, Maxwell arm κE = E) across the relaxation time τ. For
  τ ≪ Δt it is the elastic 10 kPa substrate (networks, fig. 2.5); for τ ≫ the run the arm
  never relaxes and the substrate is the elastic (1 + κ)E = 20 kPa one, where fig. 2.5 has
  clusters. Check: the compactness at the longest τ exceeds that at τ = 0 (Welch z > 2), and
  approaches that of the elastic 20 kPa control.
* 7.remodel (scenarios/ch7/remodelling_network.toml): the fig. 2.5 network on a matrix that
  flows with a fraction r of the displacement (continuity equation, E = E₀ρ²). The cells
  contract the matrix under them and stretch it between them (fig. 2.5's strain fields).
  Check: at the end the mean density under the cells exceeds that of the free matrix (Welch
  z > 2 over runs), with the mean density 1 (Σρ kept; 1e-6).
* 7.tgfb (scenarios/ch7/tgfb_branching.toml): the ch. 6 tissue on a substrate, its inhibitor
  replaced by TGF-β released from the matrix by hydrostatic stress. The cells' traction is a
  prescribed force (eq. 2.7) and the plate is homogeneous and linear: its stresses, and so the
  release, do not depend on E (u ∝ 1/E, σ = E·ε independent of E), and nothing else in this
  model reads E. Check: on 1 and 30 kPa the released amount and the compactness agree (|Welch
  z| < 2 for each), and release drives branching like the ch. 6 inhibitor (compactness with
  release below that without, release_rate = 0, Welch z > 2).
* 7.growth (scenarios/ch7/branching_proliferation.toml): the fig. 6.2 tissue with growth and
  division against the same tissue without (growth_rate = 0). The thesis (§6.5): "if we
  allow cell proliferation, branch splitting does occur". Check: more skeleton branches with
  proliferation than without, Welch z > 2.
* 7.stiffening (scenarios/ch7/stiffening_network.toml; ch. 2's single cell, pair and network
  with --set substrate.material): the ch. 2 model at 10 kPa on the linear substrate (whose
  stiffening is only perceived, eq. 2.9) against a power-law stiffening matrix whose secant
  modulus is eq. 2.9's, ε_st = 0.1 (substrate/hyperelastic.hpp). Nonlinear stiffening is
  predicted to carry a cell's strain further (Shokef & Safran 2012, PRL 108:178103; Xu &
  Safran 2015, PRE 92:032728). Measured: the exponent p of the single cell's strain decay,
  |ε|(r) ∝ r^−p (azimuthal mean over r from the cell's radius + 2 to 20 sites), the pair's
  centroid separation and the network's compactness. Check: p is smaller on the stiffening
  matrix (Welch z > 2). Added after the first run (reported, not checked): ε_st = 0.02.
"""

from __future__ import annotations

import math

import numpy as np

from figlib import (Context, Figure, Stat, Sweep, Verdict, cells_table, collective_sweep, column,
                    group, last_frame, last_metric, metrics_table, open_run, pattern_text,
                    plot_errorbars, plot_frames, run_sweep, stat, stretch_axis_deg,
                    welch_greater, welch_z, write_table)

# Bonferroni for up to 12 conditions at a 5 % family-wise rate: z = Φ⁻¹(1 − 0.05/24) ≈ 2.87;
# 2.8 is the rounded bar (a slightly stricter family-wise rate of ≈ 6 %).
NO_CUE_Z = 2.8


def orientation_order(run_dir, from_mcs: int, axis_deg: float) -> float:
    """S of one run: cos 2(θ − axis) of its cell's long axis, averaged over the samples of
    cells.csv from `from_mcs` on (one cell per run)."""
    cells = cells_table(run_dir)
    late = cells[cells["mcs"] >= from_mcs]
    theta = np.radians(column(late, "orientation_deg"))
    return float(np.mean(np.cos(2.0 * (theta - math.radians(axis_deg)))))


def late_mean(run_dir, name: str, from_mcs: int) -> float:
    cells = cells_table(run_dir)
    return float(np.mean(column(cells[cells["mcs"] >= from_mcs], name)))


def fig_7_1(ctx: Context) -> Verdict:
    if ctx.quick:
        # 200² at the scenario's density (60 cells on 300² → 27), 1000 MCS.
        moduli, reps, mcs = ["1000", "10000", "50000"], 2, 1000
        sets = ["lattice.width=200", "lattice.height=200", "init.0.count=27"]
    else:
        moduli, reps, mcs = ["1000", "5000", "10000", "20000", "50000", "100000"], 10, 2000
        sets = []
    c, skeleton, frames = collective_sweep(ctx, "scenarios/ch7/fa_network.toml", moduli, reps,
                                           mcs, sets)
    kpa = [float(m) / 1e3 for m in moduli]
    plot_errorbars(ctx.out / "plot.png", {"compactness": (kpa, [c[m] for m in moduli])},
                   "E (kPa)", "compactness", "Fig. 7.1: FA model, many cells", logx=True)
    if len(frames) == len(moduli):
        plot_frames(ctx.out / "frames.png", frames, "Fig. 7.1: patterns after the run")
    inner = min(moduli[1:-1], key=lambda m: c[m].mean)
    ends = (moduli[0], moduli[-1])
    passed = all(welch_greater(c[e], c[inner]) and welch_greater(skeleton[inner], skeleton[e])
                 for e in ends)
    return Verdict(passed, pattern_text(c, skeleton, moduli))


def fig_7_cyclic(ctx: Context) -> Verdict:
    axis = stretch_axis_deg(0)  # both scenarios stretch along y (stretch_angle_deg = 0)
    if ctx.quick:
        periods, amplitudes, reps, mcs = ["2", "50"], ["1000", "3000"], 6, 1000
        ch3_reps = 10
    else:
        periods, amplitudes, reps, mcs = ["2", "5", "10", "20", "50", "100"], ["1000", "3000"], \
            20, 2000
        ch3_reps = 40
    from_mcs = mcs // 2  # the second half: the cell has spread (fig. 4.3 settles in ≈ 300 MCS)
    sets = ["output.frame_every=0"]
    fa = run_sweep(ctx, "fa_cyclic", Sweep("scenarios/ch7/cyclic_stretch.toml",
                                           {"substrate.stretch_period_mcs": periods,
                                            "substrate.stretch_cyclic_stress": amplitudes},
                                           reps, mcs, sets))
    control = run_sweep(ctx, "fa_control", Sweep("scenarios/ch7/cyclic_stretch.toml", {}, reps,
                                                 mcs, sets + ["substrate.stretch_cyclic_stress=0"]))
    keys = ["substrate.stretch_period_mcs", "substrate.stretch_cyclic_stress"]
    s_fa = group(fa, keys, lambda r: orientation_order(r["dir"], from_mcs, axis))
    s_fa[("—", "0")] = stat([orientation_order(r["dir"], from_mcs, axis) for r in control])
    area = group(fa, keys, lambda r: late_mean(r["dir"], "area_px", from_mcs))
    area[("—", "0")] = stat([late_mean(r["dir"], "area_px", from_mcs) for r in control])

    # The ch. 3 model (fig. 3.1's contractile cell), cycling from 0 to its static 1000 Pa.
    ch3 = run_sweep(ctx, "ch3_cyclic", Sweep("scenarios/ch3/single_cell_stretch.toml",
                                             {"substrate.stretch_period_mcs": periods}, ch3_reps,
                                             500, ["output.frame_every=0",
                                                   "substrate.stretch_stress=0",
                                                   "substrate.stretch_cyclic_stress=1000"]))
    s_ch3 = group(ch3, ["substrate.stretch_period_mcs"],
                          lambda r: orientation_order(r["dir"], 250, axis))

    table = [["M2", p, a, s.mean, s.sd, s.n, area[(p, a)].mean] for (p, a), s in s_fa.items()]
    table += [["ch3", p, "1000", s.mean, s.sd, s.n, ""] for (p,), s in s_ch3.items()]
    write_table(ctx.out / "figure.csv", ["model", "period_mcs", "cyclic_stress_pa", "S_mean",
                                         "S_sd", "n", "area_sites"], table)
    x = [float(p) for p in periods]
    series = {f"M2, {a} Pa": (x, [s_fa[(p, a)] for p in periods]) for a in amplitudes}
    series["ch. 3 model, 1000 Pa"] = (x, [s_ch3[(p,)] for p in periods])
    plot_errorbars(ctx.out / "plot.png", series, "period (MCS)",
                   "S = <cos 2(θ − θ_stretch)>", "Cyclic stretch: orientation order "
                   "(+1 along, −1 across)", logx=True)

    no_cue = all(abs(s.mean) <= NO_CUE_Z * s.sem for s in s_fa.values() if s.n > 1)
    parallel = all(welch_greater(s, Stat(0.0, 0.0, s.n)) for s in s_ch3.values())
    fa_text = "; ".join(f"P={p}, {a} Pa: S {s.text()}, area {area[(p, a)].mean:.0f} sites"
                        for (p, a), s in s_fa.items())
    ch3_text = "; ".join(f"P={p}: S {s.text()}" for (p,), s in s_ch3.items())
    return Verdict(no_cue and parallel,
                   f"M2 (no cue predicted, |S| ≤ {NO_CUE_Z} SE: {'yes' if no_cue else 'NO'}): "
                   f"{fa_text}. Ch. 3 model (parallel predicted: {'yes' if parallel else 'NO'}): "
                   f"{ch3_text}. Neither aligns across the stretch as cells do in experiments")


def fig_7_viscous(ctx: Context) -> Verdict:
    metrics = ['output.metrics=["compactness","branch_length_total"]']
    if ctx.quick:
        taus, reps, mcs = ["0", "300", "30000"], 3, 1000
        sets = ["lattice.width=200", "lattice.height=200"]  # the 2.5 quick size
    else:
        taus, reps, mcs = ["0", "30", "100", "300", "1000", "3000", "30000"], 10, 3000
        sets = []
    sets += [f"output.metrics_every={mcs // 4}", f"output.frame_every={mcs}"] + metrics
    rows = run_sweep(ctx, "sweep", Sweep("scenarios/ch7/viscoelastic_network.toml",
                                         {"substrate.relaxation_time": taus}, reps, mcs, sets))
    # The τ → ∞ limit: the elastic substrate of the instantaneous modulus (1 + κ)E = 20 kPa.
    stiff = run_sweep(ctx, "elastic_20kPa", Sweep("scenarios/ch2/network.toml",
                                                  {"substrate.youngs_modulus": ["20000"]}, reps,
                                                  mcs, sets))
    key = "substrate.relaxation_time"
    c = group(rows, [key], lambda r: last_metric(r["dir"], "compactness"))
    skeleton = group(rows, [key], lambda r: last_metric(r["dir"], "branch_length_total"))
    c_stiff = stat([last_metric(r["dir"], "compactness") for r in stiff])
    write_table(ctx.out / "figure.csv", ["relaxation_time_s", "compactness_mean",
                                         "compactness_sd", "skeleton_mean", "n"],
                [[t, c[(t,)].mean, c[(t,)].sd, skeleton[(t,)].mean, c[(t,)].n] for t in taus]
                + [["elastic 20 kPa", c_stiff.mean, c_stiff.sd, "", c_stiff.n]])
    # τ = 0 drawn at a tenth of the smallest positive τ on the log axis.
    x = [float(t) if float(t) > 0 else float(taus[1]) / 10 for t in taus]
    plot_errorbars(ctx.out / "plot.png", {"Zener, E = 10 kPa, κ = 1": (x, [c[(t,)] for t in taus]),
                                         "elastic 20 kPa": ([x[-1]], [c_stiff])},
                   "relaxation time τ (s; leftmost: τ = 0)", "compactness",
                   "Network on a viscoelastic substrate", logx=True)
    frames = [(f"τ = {r[key]} s", last_frame(r["dir"])) for r in rows if r["replicate"] == "0"]
    if all(f for _, f in frames):
        plot_frames(ctx.out / "frames.png", frames, "Network patterns against τ")
    longest, elastic = (taus[-1],), (taus[0],)
    passed = welch_greater(c[longest], c[elastic])
    return Verdict(passed, "compactness " + ", ".join(f"τ={t} s {c[(t,)].text()}" for t in taus)
                   + f"; elastic 20 kPa {c_stiff.text()}; skeleton length "
                   + ", ".join(f"τ={t} s {skeleton[(t,)].mean:.0f}" for t in taus) + " sites")


def released(run_dir) -> float:
    """TGF-β released from the matrix over the run (summary.json: fields.tgfb.secreted)."""
    return float(open_run(run_dir).summary["fields"]["tgfb"]["secreted"])


def fig_7_remodel(ctx: Context) -> Verdict:
    metrics = ['output.metrics=["compactness","branch_length_total"]']
    if ctx.quick:
        rates, reps, mcs = ["0", "0.05"], 3, 1000
        sets = ["lattice.width=200", "lattice.height=200"]
    else:
        rates, reps, mcs = ["0", "0.01", "0.02", "0.05", "0.1"], 10, 3000
        sets = []
    sets += [f"output.metrics_every={mcs // 4}", f"output.frame_every={mcs}"] + metrics
    rows = run_sweep(ctx, "sweep", Sweep("scenarios/ch7/remodelling_network.toml",
                                         {"substrate.remodelling_rate": rates}, reps, mcs, sets))
    key = "substrate.remodelling_rate"
    c = group(rows, [key], lambda r: last_metric(r["dir"], "compactness"))
    remodelled = [r for r in rows if float(r[key]) > 0]

    def density(part: str) -> dict:
        """summary.json's matrix_density[part] per remodelling rate."""
        return group(remodelled, [key],
                     lambda r: open_run(r["dir"]).summary["matrix_density"][part])

    under, free, mean = density("under_cells_mean"), density("medium_mean"), density("mean")
    write_table(ctx.out / "figure.csv", ["remodelling_rate", "compactness_mean", "compactness_sd",
                                         "density_under_cells", "density_free", "n"],
                [[r, c[(r,)].mean, c[(r,)].sd,
                  under[(r,)].mean if (r,) in under else 1.0,
                  free[(r,)].mean if (r,) in free else 1.0, c[(r,)].n] for r in rates])
    plot_errorbars(ctx.out / "plot.png", {"compactness": (list(range(len(rates))),
                                                          [c[(r,)] for r in rates])},
                   "remodelling rate r (per MCS)", "compactness at the end",
                   "Network on a remodelled matrix", xticklabels=rates)
    frames = [(f"r = {r[key]}", last_frame(r["dir"])) for r in rows if r["replicate"] == "0"]
    if all(f for _, f in frames):
        plot_frames(ctx.out / "frames.png", frames, "Network on a remodelled matrix (E shown)")
    compacted = all(welch_greater(under[k], free[k]) for k in under)
    kept = all(abs(m.mean - 1.0) <= 1e-6 for m in mean.values())
    return Verdict(compacted and kept,
                   "compactness " + ", ".join(f"r={r} {c[(r,)].text()}" for r in rates)
                   + "; density under cells " + ", ".join(f"r={k[0]} {v.text()}"
                                                          for k, v in under.items())
                   + ", free matrix " + ", ".join(f"r={k[0]} {v.text()}" for k, v in free.items())
                   + ", mean " + ", ".join(f"{v.mean:.6f}" for v in mean.values()))


def fig_7_tgfb(ctx: Context) -> Verdict:
    sets = ["output.metrics_every=250", "output.field_vti_every=0",
            'output.metrics=["compactness","branch_count"]']
    if ctx.quick:
        sets += ["lattice.width=200", "lattice.height=200", "init.0.count=200"]
        reps, mcs = 4, 2000
    else:
        reps, mcs = 10, 20000
    sets.append(f"output.frame_every={mcs}")
    scenario = "scenarios/ch7/tgfb_branching.toml"
    rows = run_sweep(ctx, "sweep", Sweep(scenario, {"substrate.youngs_modulus": ["1000", "30000"]},
                                         reps, mcs, sets))
    control = run_sweep(ctx, "no_release", Sweep(scenario, {}, reps, mcs,
                                                 sets + ["fields.tgfb.release_rate=0"]))
    key = "substrate.youngs_modulus"
    c = group(rows, [key], lambda r: last_metric(r["dir"], "compactness"))
    amount = group(rows, [key], lambda r: released(r["dir"]))
    c_none = stat([last_metric(r["dir"], "compactness") for r in control])
    soft, stiff = ("1000",), ("30000",)
    write_table(ctx.out / "figure.csv", ["condition", "compactness_mean", "compactness_sd",
                                         "released_mean", "released_sd", "n"],
                [["1 kPa", c[soft].mean, c[soft].sd, amount[soft].mean, amount[soft].sd,
                  c[soft].n],
                 ["30 kPa", c[stiff].mean, c[stiff].sd, amount[stiff].mean, amount[stiff].sd,
                  c[stiff].n],
                 ["no release", c_none.mean, c_none.sd, 0.0, 0.0, c_none.n]])
    plot_errorbars(ctx.out / "plot.png", {"compactness": ([0, 1, 2], [c[soft], c[stiff], c_none])},
                   "", "compactness at the end", "Stress-released TGF-β: soft, stiff, none",
                   xticklabels=["1 kPa", "30 kPa", "no release"])
    frames = [(f"{float(r[key]) / 1e3:g} kPa", last_frame(r["dir"])) for r in rows
              if r["replicate"] == "0"]
    frames += [("no release", last_frame(r["dir"])) for r in control if r["replicate"] == "0"]
    if all(f for _, f in frames):
        plot_frames(ctx.out / "frames.png", frames, "Branching with stress-released TGF-β")
    same_release = abs(welch_z(amount[soft], amount[stiff])) < 2
    same_shape = abs(welch_z(c[soft], c[stiff])) < 2
    drives = welch_greater(c_none, c[soft]) and welch_greater(c_none, c[stiff])
    return Verdict(same_release and same_shape and drives,
                   f"at MCS {mcs}: 1 kPa: compactness {c[soft].text()}, released "
                   f"{amount[soft].text('{:.4g}')}; 30 kPa: compactness {c[stiff].text()}, "
                   f"released {amount[stiff].text('{:.4g}')}; no release: compactness "
                   f"{c_none.text()} (E-independent release: "
                   f"{'yes' if same_release and same_shape else 'NO'}; release drives "
                   f"branching: {'yes' if drives else 'NO'})")


def fig_7_growth(ctx: Context) -> Verdict:
    metrics = '["compactness","branch_count","branch_length_mean","tissue_area","cell_count"]'
    sets = ["output.metrics_every=250", "output.field_vti_every=0", f"output.metrics={metrics}"]
    if ctx.quick:
        # 200 cells on 200² for 2000 MCS (the 6.2 quick size); the rate scaled ×10 so that the
        # tissue still about doubles in the shorter run (a cycle of ≈ 2000 MCS).
        sets += ["lattice.width=200", "lattice.height=200", "init.0.count=200"]
        rates, reps, mcs = ["0", "0.025"], 4, 2000
    else:
        rates, reps, mcs = ["0", "0.0025"], 10, 20000
    rows = run_sweep(ctx, "sweep", Sweep("scenarios/ch7/branching_proliferation.toml",
                                         {"proliferation.growth_rate": rates}, reps, mcs,
                                         sets + ["output.frame_every=" + str(mcs)]))
    names = ["branch_count", "compactness", "cell_count", "tissue_area", "branch_length_mean"]
    s = {n: group(rows, ["proliferation.growth_rate"], lambda r, n=n: last_metric(r["dir"], n))
         for n in names}
    without, with_growth = (rates[0],), (rates[1],)
    write_table(ctx.out / "figure.csv", ["growth_rate"] + [f"{n}_{q}" for n in names
                                                            for q in ("mean", "sd")] + ["n"],
                [[r[0]] + [v for n in names for v in (s[n][r].mean, s[n][r].sd)]
                 + [s[names[0]][r].n] for r in (without, with_growth)])
    frames = [(f"growth_rate {r['proliferation.growth_rate']}", last_frame(r["dir"]))
              for r in rows if r["replicate"] == "0"]
    if all(f for _, f in frames):
        plot_frames(ctx.out / "frames.png", frames, "Branching without and with proliferation")
    series = {}
    for label, rate in (("no proliferation", without), ("proliferation", with_growth)):
        runs = [r for r in rows if (r["proliferation.growth_rate"],) == rate]
        table = [metrics_table(r["dir"]) for r in runs]
        t = column(table[0], "mcs")
        counts = np.array([column(m, "branch_count") for m in table])
        series[label] = (list(t), [stat(counts[:, i]) for i in range(counts.shape[1])])
    plot_errorbars(ctx.out / "plot.png", series, "MCS", "skeleton branches",
                   "Branching with and without proliferation")
    passed = welch_greater(s["branch_count"][with_growth], s["branch_count"][without])

    def at(r):
        return (f"branches {s['branch_count'][r].text()}, compactness "
                f"{s['compactness'][r].text()}, cells {s['cell_count'][r].mean:.0f}, tissue "
                f"{s['tissue_area'][r].mean:.0f} sites")

    return Verdict(passed, f"at MCS {mcs}: without: {at(without)}; with g = {rates[1]} "
                           f"sites/MCS: {at(with_growth)}")


def strain_profile(run_dir) -> tuple[float, float]:
    """(p, |ε| at the cell's edge) of |ε|(r) ∝ r^−p around the run's single cell at its last
    substrate VTI: the azimuthal mean of the strain's Frobenius norm in 1-site rings about the
    cell's centroid, fitted in log–log from the cell's equivalent radius + 2 to 20 sites (inside
    the 100² plate's fixed border, 50 sites away); the edge value is the first ring's."""
    run = open_run(run_dir)
    strain = np.asarray(run.substrate()["strain_xx_yy_xy"], dtype=float)
    norm = np.sqrt(strain[..., 0] ** 2 + strain[..., 1] ** 2 + 2 * strain[..., 2] ** 2)
    cells = run.cells
    last = cells[cells["mcs"] == cells["mcs"].max()].iloc[0]
    cx, cy = float(last["centroid_x_px"]), float(last["centroid_y_px"])
    radius = math.sqrt(float(last["area_px"]) / math.pi)
    yy, xx = np.indices(norm.shape)
    r = np.hypot(xx - cx, yy - cy)
    rings = np.arange(math.ceil(radius + 2), 21)
    profile = [norm[(r >= k - 0.5) & (r < k + 0.5)].mean() for k in rings]
    slope = np.polyfit(np.log(rings), np.log(profile), 1)[0]
    return float(-slope), float(profile[0])


def pair_separation(run_dir, from_mcs: int) -> float:
    """Mean centroid distance of the two cells over the samples from `from_mcs` (sites)."""
    cells = cells_table(run_dir)
    late = cells[cells["mcs"] >= from_mcs]
    distances = []
    for _, sample in late.groupby("mcs"):
        if len(sample) == 2:
            x, y = column(sample, "centroid_x_px"), column(sample, "centroid_y_px")
            distances.append(math.hypot(x[0] - x[1], y[0] - y[1]))
    return float(np.mean(distances)) if distances else math.nan


def fig_7_stiffening(ctx: Context) -> Verdict:
    materials = ["linear", "power_stiffening"]
    key = "substrate.material"
    e10 = ["substrate.youngs_modulus=10000"]
    if ctx.quick:
        singles, pairs, nets, net_mcs = 6, 6, 4, 1000  # nets: 2 at first, too few to tell
        net_sets = ["lattice.width=200", "lattice.height=200"]  # the 2.5 quick size
    else:
        singles, pairs, nets, net_mcs = 25, 25, 5, 3000
        net_sets = []
    single_sets = e10 + ["output.substrate_vti_every=500", "output.cells_every=50",
                         "output.frame_every=500"]
    net_sets = e10 + net_sets + [f"output.metrics_every={net_mcs // 4}",
                                 f"output.frame_every={net_mcs}",
                                 'output.metrics=["compactness","branch_length_total"]']
    single = run_sweep(ctx, "single", Sweep("scenarios/ch2/single_cell.toml", {key: materials},
                                            singles, 500, single_sets))
    pair = run_sweep(ctx, "pair", Sweep(
        "scenarios/ch2/cell_pair.toml", {key: materials}, pairs, 500,
        e10 + ["output.cells_every=10", "output.frame_every=500"]))
    net = run_sweep(ctx, "network", Sweep("scenarios/ch2/network.toml", {key: materials}, nets,
                                          net_mcs, net_sets))
    # Added after the first quick run (which found no change at ε_st = 0.1, where the largest
    # strain, ≈ 4 % at the cell, stiffens the matrix by ≤ 40 %): a matrix stiffening five
    # times sooner, ε_st = 0.02, the few-% onset of fibrin (Storm et al. 2005). Reported, not
    # part of the check; the cells still perceive eq. 2.9 with ε_st = 0.1.
    strong = [f"{key}=power_stiffening", "substrate.material_stiffening_strain=0.02"]
    single_strong = run_sweep(ctx, "single_strong", Sweep("scenarios/ch2/single_cell.toml", {},
                                                          singles, 500, single_sets + strong))
    net_strong = run_sweep(ctx, "network_strong", Sweep("scenarios/ch2/network.toml", {}, nets,
                                                        net_mcs, net_sets + strong))
    strong_label = "power_stiffening ε_st=0.02"
    for r in single_strong + net_strong:
        r[key] = strong_label
    conditions = materials + [strong_label]
    single += single_strong
    net += net_strong
    profiles = {r["dir"]: strain_profile(r["dir"]) for r in single}  # one VTI read per run
    p = group(single, [key], lambda r: profiles[r["dir"]][0])
    edge = group(single, [key], lambda r: profiles[r["dir"]][1])
    area = group(single, [key], lambda r: late_mean(r["dir"], "area_px", 250))
    sep = group(pair, [key], lambda r: pair_separation(r["dir"], 250))
    comp = group(net, [key], lambda r: last_metric(r["dir"], "compactness"))
    none = stat([])
    write_table(ctx.out / "figure.csv", ["material", "decay_exponent_mean", "decay_exponent_sd",
                                         "edge_strain_mean", "single_area_mean",
                                         "pair_separation_mean", "pair_separation_sd",
                                         "compactness_mean", "compactness_sd", "n_single",
                                         "n_pair", "n_network"],
                [[m, p[(m,)].mean, p[(m,)].sd, edge[(m,)].mean, area[(m,)].mean,
                  sep.get((m,), none).mean, sep.get((m,), none).sd, comp[(m,)].mean,
                  comp[(m,)].sd, p[(m,)].n, sep.get((m,), none).n, comp[(m,)].n]
                 for m in conditions])
    x = list(range(len(conditions)))
    plot_errorbars(ctx.out / "plot.png",
                   {"strain decay exponent p": (x, [p[(m,)] for m in conditions]),
                    "network compactness × 10": (x, [Stat(comp[(m,)].mean * 10, comp[(m,)].sd * 10,
                                                          comp[(m,)].n) for m in conditions])},
                   "matrix: 0 linear (eq. 2.9 perceived), 1 ε_st = 0.1, 2 ε_st = 0.02",
                   "value", "Perceived against real strain stiffening, 10 kPa")
    frames = [(r[key], last_frame(r["dir"])) for r in net if r["replicate"] == "0"]
    if all(f for _, f in frames):
        plot_frames(ctx.out / "frames.png", frames, "Networks at 10 kPa: linear against stiffening")
    passed = welch_greater(p[("linear",)], p[("power_stiffening",)])
    z = welch_z(p[("linear",)], p[("power_stiffening",)])

    def at(m):
        pair_text = f", pair separation {sep[(m,)].text()} sites" if (m,) in sep else ""
        return (f"{m}: decay p {p[(m,)].text()}, |ε| at the cell edge {edge[(m,)].mean:.2g}, "
                f"single-cell area {area[(m,)].text()} sites{pair_text}, network compactness "
                f"{comp[(m,)].text()}")

    return Verdict(passed, "; ".join(at(m) for m in conditions)
                   + f" (check, decay at ε_st = 0.1: linear − stiffening = {z:.1f} SE)")

FIGURES_CH7 = [
    Figure("7.1", "FA model with many cells: networks? (fig. 7.1)",
           "fig. 7.1: the FA model forms networks; as fig. 2.5: an intermediate stiffness has "
           "the lowest compactness and the longest skeleton", fig_7_1),
    Figure("7.cyclic", "cyclic stretch (prediction)",
           "prediction: model M2 has no orientational cue under cyclic stretch (S = 0); the "
           "ch. 3 model aligns along it at every period (experiments: across)", fig_7_cyclic),
    Figure("7.viscous", "network on a viscoelastic substrate (prediction)",
           "prediction: long relaxation times act as the instantaneous modulus (1 + κ)E = "
           "20 kPa: the network gives way to clusters (compactness up)", fig_7_viscous),
    Figure("7.remodel", "network on a remodelled matrix (prediction)",
           "the cells compact the matrix under them (denser than the free matrix), Σρ kept; "
           "compactness reported against the rate", fig_7_remodel),
    Figure("7.tgfb", "stress-released TGF-β and branching (prediction)",
           "prediction: under prescribed traction the release does not depend on E: soft and "
           "stiff branch alike; release drives branching (against none)", fig_7_tgfb),
    Figure("7.growth", "branching with proliferation (prediction)",
           "§6.5: with proliferation, branch splitting occurs: more branches than without",
           fig_7_growth),
    Figure("7.stiffening", "perceived against real strain stiffening (prediction)",
           "prediction (Shokef & Safran 2012): a matrix that really stiffens carries a cell's "
           "strain further than eq. 2.9's perceived stiffening on a linear one (smaller decay "
           "exponent)", fig_7_stiffening),
]
