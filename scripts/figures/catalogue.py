"""The thesis figures cellmatrix reproduces: ensemble, measure, plot and expectation each.

Sizes: "full" is the thesis's ensemble (replicates, MCS, parameter values); "quick" a smaller
one that shows the same trend in minutes (CI runs the figures marked ci=True at quick size).
Pass criteria compare ensemble means with Welch's z (difference > 2 standard errors) or with
ratios whose bounds are stated next to each check; they encode the expectation of
docs/validation.md, never a recorded result.
"""

from __future__ import annotations

import math

import numpy as np

from catalogue_ch3 import FIGURES_CH3
from catalogue_ch7 import FIGURES_CH7
from figlib import (Context, Figure, Stat, Sweep, Verdict, axial_difference_deg, axial_mean_deg,
                    cells_table, collective_sweep, column, group, last_metric, last_sample,
                    metrics_table, number, open_run, pattern_text, per_value_table,
                    plot_errorbar_panels, plot_errorbars, plot_frames, run_single, run_sweep,
                    sample_at, scenario_spacing, stat, stretch_axis_deg, track_analysis,
                    welch_greater, welch_z, write_table)


def final_mean(run_dir, name: str) -> float:
    return float(np.nanmean(column(last_sample(cells_table(run_dir)), name)))


def caption_eccentricity(sample) -> float:
    """Mean over the cells of the figure captions' ξ = sqrt(1 − b²/a²) = sqrt(1 − e₁/e₂)
    (figs. 2.3D, 4.3B, 4.4; model-spec §0), from cells.csv's Methods eccentricity
    e = sqrt(1 − (e₁/e₂)²): e₁/e₂ = sqrt(1 − e²)."""
    e = column(sample, "eccentricity")
    return float(np.nanmean(np.sqrt(1.0 - np.sqrt(1.0 - e ** 2))))


def final_caption_eccentricity(run_dir) -> float:
    return caption_eccentricity(last_sample(cells_table(run_dir)))


def final_area_um2(run_dir) -> float:
    return final_mean(run_dir, "area_px") * scenario_spacing(run_dir) ** 2


def x_speed_um_per_h(ctx: Context, run_dir) -> float:
    """Durotaxis speed (µm/h): the slope of the cell's centroid x against time, least squares,
    from analysis.json (morphometry::durotaxis_speed)."""
    return number(track_analysis(ctx, run_dir)["tracks"]["durotaxis"]["mean_fit_um_per_h"])


def xs(values) -> list[float]:
    return [float(v) for v in values]


# ---- chapter 2 -----------------------------------------------------------------------------

def fig_2_1(ctx: Context) -> Verdict:
    lambdas = ["0", "10", "20"] if ctx.quick else ["0", "2", "5", "10", "15", "20"]
    reps, mcs = (8, 1000) if ctx.quick else (100, 1000)  # the thesis: n = 100
    rows = run_sweep(ctx, "sweep_lambda", Sweep("scenarios/ch2/static_strain.toml",
                                                {"energy.durotaxis.lambda": lambdas}, reps, mcs))
    length = per_value_table(ctx, rows, "energy.durotaxis.lambda",
                             {"length_px": lambda r: final_mean(r["dir"], "length_px")})["length_px"]
    angles = ["0", "45", "90", "135"] if ctx.quick else [str(a) for a in range(0, 180, 15)]
    rows_b = run_sweep(ctx, "sweep_angle", Sweep("scenarios/ch2/static_strain.toml",
                                                 {"substrate.stretch_angle_deg": angles}, reps,
                                                 mcs))
    # stretch_angle_deg 0 pulls along y: the stretch axis is 90° + angle from +x.
    worst, lines = 0.0, []
    for a in angles:
        runs = [r for r in rows_b if r["substrate.stretch_angle_deg"] == a]
        mean, resultant = axial_mean_deg([final_mean(r["dir"], "orientation_deg") for r in runs])
        error = axial_difference_deg(mean, stretch_axis_deg(a))
        worst = max(worst, error)
        lines.append(f"{a}°: cell axis {mean:.0f}° (R={resultant:.2f})")
    plot_errorbars(ctx.out / "plot.png", {"length": (xs(lambdas), [length[v] for v in lambdas])},
                   "λ_durotaxis", "cell length (sites)", "Fig. 2.1A: length vs λ_durotaxis")
    # A: longer cells with stronger guidance (Welch z > 2 between the ends). B: the mean cell
    # axis follows the stretch axis within 20° at every angle (lattice effects in fig. 2.1B are
    # within ≈ 10°; 20° leaves room for the small quick ensembles).
    passed = welch_greater(length[lambdas[-1]], length[lambdas[0]]) and worst <= 20.0
    return Verdict(passed, f"length λ=0 {length[lambdas[0]].text()}, λ={lambdas[-1]} "
                           f"{length[lambdas[-1]].text()}; stretch axis → " + "; ".join(lines) +
                   f" (worst {worst:.0f}°)")


def cell_dispersion(ctx: Context, run_dir, cell_id: int = 1, key: str = "d_sites2_per_mcs"):
    """One cell's D (sites²/MCS) from analysis.json's per-cell dispersion: by default the
    time-averaged MSD(τ) = 4Dτ + c over lags from the sampling interval to a quarter of the
    track (eq. 2.13); key "origin_d_sites2_per_mcs": the thesis's MSD from the origin (eq. 2.10,
    a line with intercept through (C(t) − C(0))² over the whole track; the mean of these
    per-track slopes is the slope of the fit to the ensemble's MSD(t))."""
    cells = track_analysis(ctx, run_dir)["tracks"]["dispersion"]["per_cell"]
    return number(next(c[key] for c in cells if c["cell"] == cell_id))


def msd_dispersion(ctx: Context, run_dir, cell_id: int = 1) -> float:
    return cell_dispersion(ctx, run_dir, cell_id)


def origin_dispersion(ctx: Context, run_dir, cell_id: int = 1) -> float:
    return cell_dispersion(ctx, run_dir, cell_id, "origin_d_sites2_per_mcs")


def fig_2_3(ctx: Context) -> Verdict:
    moduli = ["500", "4000", "8000", "12000", "16000", "32000"] if ctx.quick else [
        "500", "1000", "2000", "4000", "8000", "10000", "12000", "14000", "16000", "32000"]
    sweep = Sweep("scenarios/ch2/single_cell.toml", {"substrate.youngs_modulus": moduli},
                  # n = 100: fig. 2.3B–D
                  # quick: 1000 MCS (its tracks also give the D column); full: 500 MCS, the
                  # shapes' time (the thesis's D is fig. 2.8's own ensemble)
                  replicates=12 if ctx.quick else 100, mcs=1000 if ctx.quick else 500,
                  sets=["output.cells_every=10"])
    rows = run_sweep(ctx, "sweep", sweep)
    # The shapes are measured at 500 MCS, the time the thesis states for these measures
    # (fig. 2.7: area, length and eccentricity, n = 100, "after 500 MCS", λ = 500 being
    # fig. 2.3's value; fig. 2.3's own caption names a time, 100 MCS, only for panel A's
    # snapshots). The quick runs go on to 1000 MCS for the MSD column. Measured at the end of
    # the run first (see docs/validation-notes.md).
    shape_mcs = 500
    tables = {r["run"]: cells_table(r["dir"]) for r in rows}  # read once
    shapes = {run: sample_at(table, shape_mcs) for run, table in tables.items()}
    # Fig. 2.3A's snapshots are at 100 MCS: the peaks there are reported beside (not judged).
    early = {run: sample_at(table, 100) for run, table in tables.items()}
    early_length = group(rows, "substrate.youngs_modulus",
                         lambda r: float(np.nanmean(column(early[r["run"]], "length_px"))))
    early_ecc = group(rows, "substrate.youngs_modulus",
                      lambda r: caption_eccentricity(early[r["run"]]))

    def shape_mean(name: str):
        return lambda r: float(np.nanmean(column(shapes[r["run"]], name)))

    s = per_value_table(ctx, rows, "substrate.youngs_modulus", {
        "area_px": shape_mean("area_px"),
        "length_px": shape_mean("length_px"),
        "eccentricity": lambda r: caption_eccentricity(shapes[r["run"]]),
        "dispersion": lambda r: msd_dispersion(ctx, r["dir"])})
    area, length, ecc = s["area_px"], s["length_px"], s["eccentricity"]
    kpa = [float(m) / 1e3 for m in moduli]
    plot_errorbars(ctx.out / "plot.png", {"length (sites)": (kpa, [length[m] for m in moduli]),
                                          "area/10 (sites)": (kpa, [area[m].scaled(0.1)
                                                                    for m in moduli]),
                                          "eccentricity ×10": (kpa, [ecc[m].scaled(10)
                                                                     for m in moduli])},
                   "E (kPa)", "sites", f"Fig. 2.3B–D: single cells vs stiffness ({shape_mcs} MCS)",
                   logx=True)
    peak = max(moduli, key=lambda m: length[m].mean)
    ecc_peak = max(moduli, key=lambda m: ecc[m].mean)
    early_peak = max(moduli, key=lambda m: early_length[m].mean)
    early_ecc_peak = max(moduli, key=lambda m: early_ecc[m].mean)
    # Area rises with E; length and eccentricity peak at intermediate stiffness (8–16 kPa)
    # above both ends (Welch z > 2): §2.2.3 "on 0.5 kPa the cells contract and round up,
    # whereas cells spread isotropically on 32 kPa", so both ends are round, and the soft one
    # is also the smallest.
    passed = (welch_greater(area[moduli[-1]], area[moduli[0]]) and
              8000 <= float(peak) <= 16000 and
              welch_greater(length[peak], length[moduli[0]]) and
              welch_greater(length[peak], length[moduli[-1]]) and
              8000 <= float(ecc_peak) <= 16000 and
              welch_greater(ecc[ecc_peak], ecc[moduli[0]]) and
              welch_greater(ecc[ecc_peak], ecc[moduli[-1]]))
    return Verdict(passed, f"at {shape_mcs} MCS: area 0.5 kPa {area[moduli[0]].text()}, 32 kPa "
                           f"{area[moduli[-1]].text()}; length peak at {peak} Pa "
                           f"{length[peak].text()} (0.5 kPa {length[moduli[0]].text()}, 32 kPa "
                           f"{length[moduli[-1]].text()}); eccentricity peak at {ecc_peak} Pa "
                           f"{ecc[ecc_peak].text()} (0.5 kPa {ecc[moduli[0]].text()}, 32 kPa "
                           f"{ecc[moduli[-1]].text()}); at 100 MCS (fig. 2.3A, reported): "
                           f"length peak at {early_peak} Pa {early_length[early_peak].text()} "
                           f"(0.5 kPa {early_length[moduli[0]].text()}, 32 kPa "
                           f"{early_length[moduli[-1]].text()}), eccentricity peak at "
                           f"{early_ecc_peak} Pa {early_ecc[early_ecc_peak].text()}")


def fig_2_8(ctx: Context) -> Verdict:
    moduli = ["500", "12000", "32000"] if ctx.quick else [
        "500", "1000", "2000", "4000", "8000", "12000", "16000", "32000"]
    # One track's D has a relative spread of ≈ 50 % here whatever its length (the lags scale
    # with it), so power comes from replicates: quick takes 40 tracks of 1000 MCS per modulus
    # (a 25 % difference at z = 2 needs n ≳ 32); full is the thesis's n = 1000.
    sweep = Sweep("scenarios/ch2/single_cell.toml", {"substrate.youngs_modulus": moduli},
                  replicates=40 if ctx.quick else 1000, mcs=1000 if ctx.quick else 2000,
                  sets=["output.cells_every=5", "output.frame_every=0"])
    rows = run_sweep(ctx, "sweep", sweep)
    s = per_value_table(ctx, rows, "substrate.youngs_modulus",
                        {"D_origin_px2_per_mcs": lambda r: origin_dispersion(ctx, r["dir"]),
                         "D_time_averaged_px2_per_mcs":
                             lambda r: msd_dispersion(ctx, r["dir"])})
    d, d_avg = s["D_origin_px2_per_mcs"], s["D_time_averaged_px2_per_mcs"]
    kpa = [float(m) / 1e3 for m in moduli]
    plot_errorbars(ctx.out / "plot.png",
                   {"D, MSD from the origin (eq. 2.10)": (kpa, [d[m] for m in moduli]),
                    "D, time-averaged MSD": (kpa, [d_avg[m] for m in moduli])},
                   "E (kPa)", "D (sites²/MCS)", "Fig. 2.3E/2.8: dispersion vs stiffness", logx=True)
    # The thesis states D = 0.03–0.08 µm²/MCS (§2.3) and, matched to the endothelial
    # motilities it cites, a biphasic D peaking near 12 kPa; read together they imply the
    # ordering D(12 kPa) > D(0.5 kPa) > D(32 kPa), by ≈ 1.6× and ≈ 2.7× (D(12)/D(0.5),
    # D(12)/D(32)). Those ratios are the target, reported; the pass bar is the ordering, each
    # step by Welch z > 2, on the thesis's own D (eq. 2.10/2.13, MSD from the origin).
    soft, mid, stiff = d["500"], d["12000"], d["32000"]
    passed = welch_greater(mid, soft) and welch_greater(soft, stiff)

    def ratios(x):
        return (f"D(12)/D(0.5) {x['12000'].mean / x['500'].mean:.2f}, "
                f"D(12)/D(32) {x['12000'].mean / x['32000'].mean:.2f}")

    return Verdict(passed, "D from the origin (eq. 2.10) " +
                   ", ".join(f"{m} Pa: {d[m].text()}" for m in moduli) +
                   f" sites²/MCS, {ratios(d)} (target ≈ 1.6, ≈ 2.7); time-averaged D " +
                   ", ".join(f"{m} Pa: {d_avg[m].mean:.3g}" for m in moduli) +
                   f", {ratios(d_avg)}; pass: D(12) > D(0.5) > D(32), each by z > 2")


def pair_separation(cells, mcs: int) -> float:
    """Distance (sites) between the two cells' centroids at the sample of cells.csv (`cells`)
    taken at `mcs`."""
    sample = cells[cells["mcs"] == mcs]
    if len(sample) != 2:
        return math.nan
    x, y = column(sample, "centroid_x_px"), column(sample, "centroid_y_px")
    return float(math.hypot(x[1] - x[0], y[1] - y[0]))


def contact_events(ctx: Context, run_dir) -> float:
    """Contacts made (fig. 2.4E): samples of metrics.csv at which the pair touches after a
    sample at which it did not, from analysis.json."""
    return number(track_analysis(ctx, run_dir)["metrics_contacts"]["events"])


def obtuse_fraction(metrics, from_mcs: int = 20) -> float:
    """Fig. 2.4F: the fraction of the MCS from `from_mcs` on at which the two cells' axes make
    an obtuse angle (touching or not)."""
    rows = metrics[metrics["mcs"] >= from_mcs]
    return float(np.nanmean(column(rows, "pair_head_to_tail_obtuse")))


def fig_2_4(ctx: Context) -> Verdict:
    moduli = ["4000", "12000", "32000"] if ctx.quick else [
        "500", "1000", "2000", "4000", "8000", "10000", "12000", "14000", "16000", "32000"]
    reps = 24 if ctx.quick else 100  # the thesis's n = 100
    vary = {"substrate.youngs_modulus": moduli}
    pair_sets = ["output.cells_every=5", "output.frame_every=0", "output.metrics_every=1",
                 'output.metrics=["contact_pairs","pair_head_to_tail_obtuse"]']
    pairs = run_sweep(ctx, "pairs", Sweep("scenarios/ch2/cell_pair.toml", vary, reps, 500,
                                          pair_sets))
    # B–D compare the MSDs over 5000 MCS (the thesis's t-test is at 5000 MCS): over 500 MCS a
    # pair at 12 kPa is still pulling itself together, which adds directed motion; a bound
    # pair disperses slowly only on the longer time scale. Quick: 12 kPa only.
    long_vary = {"substrate.youngs_modulus": ["12000"] if ctx.quick else moduli}
    long_reps = 16 if ctx.quick else 100
    track_sets = ["output.cells_every=10", "output.frame_every=0"]
    pairs_long = run_sweep(ctx, "pairs_5000", Sweep("scenarios/ch2/cell_pair.toml", long_vary,
                                                    long_reps, 5000, track_sets))
    singles = run_sweep(ctx, "singles_5000", Sweep("scenarios/ch2/single_cell.toml", long_vary,
                                                   long_reps, 5000, track_sets))
    key = "substrate.youngs_modulus"
    d_single = group(singles, key, lambda r: msd_dispersion(ctx, r["dir"]))
    d_pair = group(pairs_long, key,
                   lambda r: 0.5 * (msd_dispersion(ctx, r["dir"], 1) +
                                    msd_dispersion(ctx, r["dir"], 2)))
    pair_metrics = {r["run"]: metrics_table(r["dir"]) for r in pairs}  # read once
    contacts = group(pairs, key, lambda r: contact_events(ctx, r["dir"]))
    obtuse = group(pairs, key, lambda r: obtuse_fraction(pair_metrics[r["run"]]))
    missing = Stat(math.nan, math.nan, 0)
    write_table(ctx.out / "figure.csv",
                [key, "D_single_mean", "D_single_sd", "D_single_n", "D_pair_mean", "D_pair_sd",
                 "D_pair_n", "contacts_mean", "contacts_sd", "obtuse_fraction_mean",
                 "obtuse_fraction_sd", "n"],
                [[m, d_single.get(m, missing).mean, d_single.get(m, missing).sd,
                  d_single.get(m, missing).n, d_pair.get(m, missing).mean,
                  d_pair.get(m, missing).sd, d_pair.get(m, missing).n, contacts[m].mean,
                  contacts[m].sd, obtuse[m].mean, obtuse[m].sd, obtuse[m].n] for m in moduli])
    kpa = [float(m) / 1e3 for m in moduli]
    long_kpa = [float(m) / 1e3 for m in long_vary[key]]
    plot_errorbars(ctx.out / "plot.png",
                   {"D single ×100": (long_kpa, [d_single[m].scaled(100)
                                                 for m in long_vary[key]]),
                    "D pair ×100": (long_kpa, [d_pair[m].scaled(100) for m in long_vary[key]]),
                    "contacts made": (kpa, [contacts[m] for m in moduli]),
                    "obtuse fraction ×10": (kpa, [obtuse[m].scaled(10) for m in moduli])},
                   "E (kPa)", "(see legend)", "Fig. 2.4B–F: pairs vs singles", logx=True)
    soft, mid, stiff = "4000", "12000", "32000"
    # B–D: at 12 kPa pairs disperse more slowly than single cells (Welch z > 2; the thesis:
    # paired t-test p < 0.05 at 12 kPa only). E: most contacts at intermediate stiffness — the
    # 12 kPa count above both 4 and 32 kPa (Welch z > 2). F: at 12 kPa the obtuse fraction is
    # above the chance level 1/4 by more than 2 standard errors (thesis: 55/100, binomial
    # p < 1e-8).
    slower = welch_greater(d_single[mid], d_pair[mid])
    more_contacts = welch_greater(contacts[mid], contacts[soft]) and \
        welch_greater(contacts[mid], contacts[stiff])
    aligned = obtuse[mid].mean - 0.25 > 2 * obtuse[mid].sem
    passed = slower and more_contacts and aligned
    # Whether the pairs stay together decides B–D: their centroid separation (sites) over time.
    at_mid = [r for r in pairs_long if r[key] == mid]
    long_tables = {r["run"]: cells_table(r["dir"]) for r in at_mid}  # read once
    separation = {t: stat([pair_separation(long_tables[r["run"]], t) for r in at_mid])
                  for t in (500, 1000, 2000, 5000)}
    # The authors' original ch. 2 code on the same set-up (one rank of its public MPI port,
    # 14 seeds; docs/validation-notes.md) separates its pairs the same way.
    original = ("B–D not reproduced by the original code either (its pairs: 22 → 25 → 28 → 36 "
                "sites apart at 500/1000/2000/5000 MCS, pair MSD/4t 0.013 vs single 0.0065 at "
                "5000 MCS, n = 14)")
    return Verdict(passed, f"{'' if slower else original + '; '}"
                           f"D over 5000 MCS at 12 kPa: single {d_single[mid].text()}, pair "
                           f"{d_pair[mid].text()} sites²/MCS; pair separation at 12 kPa "
                           + ", ".join(f"{t} MCS {separation[t].text('{:.1f}')}"
                                       for t in separation) +
                   " sites; contacts made in 500 MCS: "
                           + ", ".join(f"{float(m) / 1e3:g} kPa {contacts[m].text()}"
                                       for m in (soft, mid, stiff)) +
                   "; obtuse fraction: " + ", ".join(f"{float(m) / 1e3:g} kPa "
                                                      f"{obtuse[m].text()}"
                                                      for m in (soft, mid, stiff)))


def ch2_collective_sweep(ctx: Context, scenario: str, moduli: list[str]):
    """Figs. 2.5 and 2.6: collective_sweep with 25 runs of 3000 MCS, or quick 3 runs of 1000
    MCS on 200 × 200 sites."""
    if ctx.quick:
        return collective_sweep(ctx, scenario, moduli, 3, 1000,
                                ["lattice.width=200", "lattice.height=200"])
    return collective_sweep(ctx, scenario, moduli, 25, 3000, [])


def fig_2_5(ctx: Context) -> Verdict:
    moduli = ["1000", "4000", "10000", "32000"] if ctx.quick else [
        "500", "1000", "2000", "4000", "8000", "10000", "12000", "16000", "32000"]
    # Quick: 200 × 200 sites at the thesis's density (≈ 200 cells instead of ≈ 450).
    c, skeleton, frames = ch2_collective_sweep(ctx, "scenarios/ch2/network.toml", moduli)
    kpa = [float(m) / 1e3 for m in moduli]
    plot_errorbars(ctx.out / "plot.png",
                   {"compactness": (kpa, [c[m] for m in moduli]),
                    "skeleton length / 1000 sites": (kpa, [skeleton[m].scaled(1e-3)
                                                           for m in moduli])},
                   "E (kPa)", "", "Fig. 2.5: network formation vs stiffness", logx=True)
    if frames:
        plot_frames(ctx.out / "frames.png", frames, "Fig. 2.5A: patterns after the run")
    # A network is one connected tissue with lacunae: a low compactness and a long skeleton.
    # Clusters (0.5–4 and 16–32 kPa) are compact blobs whose largest one fills much of its
    # hull. Pass: at 10 kPa the compactness is below, and the skeleton length above, those at
    # 4 kPa and at 32 kPa, each by Welch z > 2.
    net, soft, stiff = "10000", "4000", "32000"
    passed = all(welch_greater(c[o], c[net]) and welch_greater(skeleton[net], skeleton[o])
                 for o in (soft, stiff))
    return Verdict(passed, pattern_text(c, skeleton, moduli))


def fig_2_6(ctx: Context) -> Verdict:
    moduli = ["4000", "10000", "32000"] if ctx.quick else [
        "500", "1000", "2000", "4000", "8000", "10000", "12000", "14000", "16000", "32000"]
    # Quick: the same 113-cell disc on 200 × 200 sites (room for sprouts of ≈ 60 sites).
    c, skeleton, frames = ch2_collective_sweep(ctx, "scenarios/ch2/spheroid.toml", moduli)
    kpa = [float(m) / 1e3 for m in moduli]
    plot_errorbars(ctx.out / "plot.png", {"compactness": (kpa, [c[m] for m in moduli])},
                   "E (kPa)", "compactness of the spheroid", "Fig. 2.6: spheroid sprouting",
                   logx=True)
    if frames:
        plot_frames(ctx.out / "frames.png", frames, "Fig. 2.6A: spheroids after the run")
    # Sprouts make the spheroid's outline concave: its compactness (largest component / its
    # convex hull) drops. Pass: at 10 kPa the compactness is below that at 4 kPa and at
    # 32 kPa (both stay intact: round) by Welch z > 2.
    passed = welch_greater(c["4000"], c["10000"]) and welch_greater(c["32000"], c["10000"])
    return Verdict(passed, "compactness " + ", ".join(f"{float(m) / 1e3:g} kPa {c[m].text()}"
                                                        for m in moduli))


# ---- chapter 4 -----------------------------------------------------------------------------

def fig_4_2(ctx: Context) -> Verdict:
    moduli = ["1000", "5000", "50000", "100000"] if ctx.quick else [
        "1000", "5000", "10000", "20000", "50000", "100000", "1e11"]
    sweep = Sweep("scenarios/ch4/m1_spreading.toml", {"substrate.youngs_modulus": moduli},
                  replicates=2 if ctx.quick else 25, mcs=400 if ctx.quick else 2000)
    rows = run_sweep(ctx, "sweep", sweep)
    s = per_value_table(ctx, rows, "substrate.youngs_modulus",
                        {"area_um2": lambda r: final_area_um2(r["dir"])})["area_um2"]
    finite = [m for m in moduli if m != "1e11"]
    plot_errorbars(ctx.out / "plot.png",
                   {"M1": ([float(m) / 1e3 for m in finite], [s[m] for m in finite])},
                   "E (kPa)", "cell area (µm²)", "Fig. 4.2B: area vs stiffness (M1)", logx=True)
    soft, stiff, stiffer = s["1000"], s["50000"], s["100000"]
    ratio = stiff.mean / soft.mean
    # The thesis: ≈ 2.5× from 1 to 50 kPa and a plateau from 50 kPa. Accept a clear rise
    # (Welch z > 2 and ratio ≥ 1.8) and a plateau (100 kPa within ±20 % of 50 kPa).
    plateau = abs(stiffer.mean / stiff.mean - 1) <= 0.2
    passed = welch_greater(stiff, soft) and ratio >= 1.8 and plateau
    return Verdict(passed, f"area 1 kPa {soft.text()} µm², 50 kPa {stiff.text()}, "
                           f"100 kPa {stiffer.text()}; ratio 50/1 kPa {ratio:.2f}")


def fig_4_3(ctx: Context) -> Verdict:
    moduli = ["1000", "50000", "1e11"] if ctx.quick else [
        "1000", "5000", "10000", "20000", "50000", "100000", "1e11"]
    sweep = Sweep("scenarios/ch4/m2_elongation.toml", {"substrate.youngs_modulus": moduli},
                  replicates=3 if ctx.quick else 25, mcs=1000 if ctx.quick else 2000)
    rows = run_sweep(ctx, "sweep", sweep)
    s = per_value_table(ctx, rows, "substrate.youngs_modulus",
                        {"eccentricity": lambda r: final_caption_eccentricity(r["dir"])})
    e = s["eccentricity"]
    labels = [m for m in moduli]
    ticks = ["glass" if m == "1e11" else f"{float(m) / 1000:g}" for m in labels]
    plot_errorbars(ctx.out / "plot.png",
                   {"M2": (list(range(len(labels))), [e[m] for m in labels])},
                   "E (kPa; glass = 1e11 Pa)", "eccentricity",
                   "Fig. 4.3B: eccentricity vs stiffness (M2)", xticklabels=ticks)
    mid = max((m for m in moduli if m not in ("1000", "1e11")), key=lambda m: e[m].mean)
    passed = welch_greater(e[mid], e["1000"]) and welch_greater(e[mid], e["1e11"])
    return Verdict(passed, f"eccentricity 1 kPa {e['1000'].text()}, {mid} Pa {e[mid].text()}, "
                           f"glass {e['1e11'].text()} (biphasic: peak inside)")


def fig_4_4(ctx: Context) -> Verdict:
    velocities = ["10", "1000"] if ctx.quick else ["10", "100", "1000"]
    moduli = ["5000"] if ctx.quick else ["1000", "5000", "10000", "50000", "100000"]
    sweep = Sweep("scenarios/ch4/motor_velocity.toml",
                  {"adhesions.motor_velocity": velocities, "substrate.youngs_modulus": moduli},
                  replicates=3 if ctx.quick else 25, mcs=600 if ctx.quick else 2000)
    rows = run_sweep(ctx, "sweep", sweep)
    keys = ["adhesions.motor_velocity", "substrate.youngs_modulus"]
    area = group(rows, keys, lambda r: final_area_um2(r["dir"]))
    ecc = group(rows, keys, lambda r: final_caption_eccentricity(r["dir"]))
    write_table(ctx.out / "figure.csv", ["motor_velocity_nm_s", "youngs_modulus_pa", "area_mean",
                                         "area_sd", "eccentricity_mean", "eccentricity_sd", "n"],
                [[v, m, area[(v, m)].mean, area[(v, m)].sd, ecc[(v, m)].mean, ecc[(v, m)].sd,
                  area[(v, m)].n] for v in velocities for m in moduli])
    # Fig. 4.4C and D: area and eccentricity against v₀, one line per E.
    panels = [({f"{float(m) / 1e3:g} kPa": (xs(velocities), [stats[(v, m)] for v in velocities])
                for m in moduli}, label, title)
              for stats, label, title in ((area, "cell area (µm²)", "Fig. 4.4C: area vs v₀"),
                                          (ecc, "eccentricity", "Fig. 4.4D: eccentricity vs v₀"))]
    plot_errorbar_panels(ctx.out / "plot.png", panels, "motor velocity v₀ (nm/s)", logx=True)
    slow, fast = velocities[0], velocities[-1]
    spread_faster = welch_greater(area[(fast, "5000")], area[(slow, "5000")])
    text = (f"on 5 kPa: area v₀=10 {area[(slow, '5000')].text()} µm², v₀=1000 "
            f"{area[(fast, '5000')].text()}; eccentricity {ecc[(slow, '5000')].text()} → "
            f"{ecc[(fast, '5000')].text()}")
    if ctx.quick:  # 3 runs of 600 MCS: the area only (the cells have not finished elongating)
        return Verdict(spread_faster, text)
    # The thesis (§4.3.4): with 1000 nm/s "cell area saturates already at 5 kPa and cells
    # elongate on a larger stiffness regime (5 kPa – 100 kPa)"; with 10 nm/s "cells do not
    # elongate at all, while they still spread well on stiff matrices". Each by Welch z > 2
    # (|z| < 2 for the saturation).
    stiff = [m for m in moduli if float(m) >= 5000]
    fast_elongate = all(welch_greater(ecc[(fast, m)], ecc[(slow, m)]) for m in stiff)
    saturated = abs(welch_z(area[(fast, "5000")], area[(fast, moduli[-1])])) < 2
    slow_spread = welch_greater(area[(slow, moduli[-1])], area[(slow, moduli[0])])
    def ecc_of(v: str) -> str:
        return ", ".join(f"{float(m) / 1e3:g} kPa {ecc[(v, m)].mean:.2f}" for m in moduli)

    def area_of(v: str) -> str:
        return ", ".join(f"{float(m) / 1e3:g} kPa {area[(v, m)].mean:.3g}" for m in moduli)

    text += (f". Eccentricity v₀=10: {ecc_of(slow)}; v₀=100: {ecc_of('100')}; v₀=1000: "
             f"{ecc_of(fast)} (faster elongate at 5–100 kPa: {'yes' if fast_elongate else 'NO'}). "
             f"Area (µm²) v₀=10: {area_of(slow)} (slow motors spread on stiff matrices: "
             f"{'yes' if slow_spread else 'NO'}); v₀=1000: {area_of(fast)} (saturated from 5 kPa: "
             f"{'yes' if saturated else 'NO'}); n = {area[(fast, '5000')].n} each")
    return Verdict(spread_faster and fast_elongate and saturated and slow_spread, text)


def fig_4_5(ctx: Context) -> Verdict:
    slopes = ["5", "20"] if ctx.quick else ["5", "10", "20", "30", "50"]
    # Quick: 4 runs per slope. One run's speed over 1500 MCS scatters by ≈ 4 µm/h, so 2 runs
    # (the first plan) could not tell 5 µm/h from 0 (changed after that FAIL, see
    # docs/validation-notes.md).
    sweep = Sweep("scenarios/ch4/durotaxis.toml", {"substrate.gradient_slope": slopes},
                  replicates=4 if ctx.quick else 25, mcs=1500 if ctx.quick else 10000)
    rows = run_sweep(ctx, "sweep", sweep)
    s = per_value_table(ctx, rows, "substrate.gradient_slope",
                        {"speed_um_per_h": lambda r: x_speed_um_per_h(ctx, r["dir"])})["speed_um_per_h"]
    plot_errorbars(ctx.out / "plot.png", {"durotaxis": (xs(slopes), [s[v] for v in slopes])},
                   "gradient slope (Pa/µm)", "speed up the gradient (µm/h)",
                   "Fig. 4.5B: durotaxis speed vs slope")
    # "a few µm/h up a 20 Pa/µm gradient" (thesis 4.3 µm/h): mean speed > 0 by 2 standard
    # errors; steeper is faster: the steepest slope's mean above the shallowest one's.
    v20 = s["20"]
    passed = v20.mean > 2 * (v20.sem if v20.n > 1 else math.inf) and \
        s[slopes[-1]].mean > s[slopes[0]].mean
    return Verdict(passed, "speed " + ", ".join(f"{v} Pa/µm: {s[v].text()} µm/h" for v in slopes))


# ---- chapter 5 -----------------------------------------------------------------------------

def fig_5_3(ctx: Context) -> Verdict:
    furin = ["0", "0.5e-6", "1e-6", "2e-6", "3e-6", "5e-6"]
    x180 = []
    for f in furin:
        run = run_single(ctx, f"F_{f}", "scenarios/ch5/nodal.toml", [f"nodal.furin={f}"])
        signal = open_run(run).table("signal.csv")
        at = signal[(signal["time_min"] - 180.0).abs() < 1e-9].iloc[0]
        # An empty x_signal (NaN): no position reaches the threshold, a range of 0.
        x180.append(0.0 if math.isnan(at["x_signal_um"]) else float(at["x_signal_um"]))
    write_table(ctx.out / "figure.csv", ["furin_mol_per_l", "x_signal_180min_um"],
                list(zip(furin, x180)))
    plot_errorbars(ctx.out / "plot.png",
                   {"180 min": ([float(f) * 1e6 for f in furin], [Stat(x, 0, 1) for x in x180])},
                   "FurinA F (µmol/L)", "x_signal at 180 min (µm)", "Fig. 5.3: signal range vs F")
    increments = np.diff(x180[1:])
    # No FurinA ⇒ no signal; range increases with F; and saturates: the last increment per
    # unit F is less than half the first.
    per_f = increments / np.diff([float(f) for f in furin[1:]])
    passed = x180[0] == 0.0 and bool(np.all(increments > 0)) and per_f[-1] < 0.5 * per_f[0]
    return Verdict(passed, "x_signal(180 min) = " + ", ".join(
        f"{x:.0f} µm (F={f})" for f, x in zip(furin, x180)))


# ---- chapter 6 -----------------------------------------------------------------------------

BRANCHING_QUICK = ["lattice.width=200", "lattice.height=200", "init.0.count=200"]
BRANCHING_OUTPUT = ["output.metrics_every=250", "output.frame_every=0",
                    "output.field_vti_every=0"]


def branching_sweep(ctx: Context, key: str, values: list[str],
                    metrics: str = '["compactness"]', name: str = "sweep",
                    extra_sets: tuple[str, ...] | list[str] = (),
                    quick_replicates: int = 3) -> list[dict]:
    sets = BRANCHING_OUTPUT + [f"output.metrics={metrics}"] + \
        (BRANCHING_QUICK if ctx.quick else []) + list(extra_sets)
    sweep = Sweep("scenarios/ch6/branching.toml", {key: values} if key else {},
                  # n = 100: figs. 6.2–6.5
                  replicates=quick_replicates if ctx.quick else 100,
                  mcs=2000 if ctx.quick else 20000,
                  sets=sets)
    return run_sweep(ctx, name, sweep)


def fig_6_2(ctx: Context) -> Verdict:
    rows = branching_sweep(ctx, "", [])
    series = [metrics_table(r["dir"]) for r in rows]
    mcs = column(series[0], "mcs")
    c = np.array([column(s, "compactness") for s in series])
    stats = [stat(c[:, i]) for i in range(c.shape[1])]
    write_table(ctx.out / "figure.csv", ["mcs", "compactness_mean", "compactness_sd", "n"],
                [[int(m), s.mean, s.sd, s.n] for m, s in zip(mcs, stats)])
    plot_errorbars(ctx.out / "plot.png", {"χ = 250": (list(mcs), stats)}, "MCS", "compactness",
                   "Fig. 6.2B: compactness over time")
    start, end = stats[0], stats[-1]
    passed = welch_greater(start, end)
    return Verdict(passed, f"compactness MCS 0 {start.text()} → MCS {int(mcs[-1])} {end.text()}")


def branching_parameter(ctx: Context, key: str, values: list[str], label: str,
                        logx: bool = False):
    rows = branching_sweep(ctx, key, values)
    s = per_value_table(ctx, rows, key,
                        {"compactness": lambda r: last_metric(r["dir"], "compactness")})
    c = s["compactness"]
    # A log axis needs positive x: the value 0 is drawn at a tenth of the smallest other one.
    positive = [float(v) for v in values if float(v) > 0]
    x = [float(v) if float(v) > 0 or not logx else min(positive) / 10 for v in values]
    plot_errorbars(ctx.out / "plot.png", {"final": (x, [c[v] for v in values])}, label,
                   "compactness at the end", f"compactness vs {label}", logx=logx)
    return c


def fig_6_3(ctx: Context) -> Verdict:
    values = ["5", "50"] if ctx.quick else ["1", "5", "10", "25", "50", "75", "100"]
    c = branching_parameter(ctx, "cpm.temperature", values, "T")
    # No branching at low T: the tissue stays compact (higher compactness) at the lowest T.
    passed = welch_greater(c[values[0]], c["50"])
    return Verdict(passed, "compactness " + ", ".join(f"T={v}: {c[v].text()}" for v in values))


def fig_6_4(ctx: Context) -> Verdict:
    # §6.2.3: no branching at low χ; branches break off the tissue at high χ; "for more
    # extreme values of χ, branching does not start, because every extension is very costly".
    # The upper end must be in that last regime: at χ = 2000–5000 pieces still break off
    # (compactness 0.4–0.9 at quick size), from χ ≈ 20000 the tissue stays round.
    values = ["0", "250", "20000"] if ctx.quick else ["0", "50", "100", "250", "500", "1000",
                                                      "2000", "5000", "20000"]
    c = branching_parameter(ctx, "energy.inhibition.chi", values, "χ", logx=True)
    inner = min((v for v in values[1:-1]), key=lambda v: c[v].mean)
    # Biphasic in χ: an intermediate χ branches most (lowest compactness) against both ends.
    passed = welch_greater(c[values[0]], c[inner]) and welch_greater(c[values[-1]], c[inner])
    return Verdict(passed, "compactness " + ", ".join(f"χ={v}: {c[v].text()}" for v in values))


BRANCH_METRICS = '["compactness","branch_thickness","branch_length_mean","branch_length_thesis"]'


def branch_shape(rows: list[dict], key: str) -> dict[str, dict[str, Stat]]:
    """Per value of `key`: the final thickness (§6.5.1 granulometry), the thesis's
    disc-removal branch length (§6.4.4) and the polyline skeleton length, all in sites."""
    return {name: group(rows, key, lambda r, n=name: last_metric(r["dir"], n))
            for name in ("branch_thickness", "branch_length_thesis", "branch_length_mean")}


def fig_6_5(ctx: Context) -> Verdict:
    # γ01 = J01 − J11/2 (§6.4.1) with J11 = 20: J01 = 30, 50, 70 → γ01 = 20, 40, 60.
    j01 = ["30", "70"] if ctx.quick else ["20", "30", "40", "50", "60", "70", "80"]
    values = ['{"epithelial:medium"=%s,"epithelial:epithelial"=20}' % j for j in j01]
    key = "energy.adhesion.J"
    # Quick: 10 runs per value (thickness is a whole radius, so 3 runs resolve it poorly).
    reps = 10
    rows = branching_sweep(ctx, key, values, BRANCH_METRICS, quick_replicates=reps)
    shape = branch_shape(rows, key)
    # The adhesion neighbourhood of ch. 6 is not stated (branching.toml assumes order 1): the
    # two ends of the γ01 range again at order 2, reported beside (not judged).
    ends = [values[0], values[-1]]
    order2 = branch_shape(branching_sweep(ctx, key, ends, BRANCH_METRICS, "order2",
                                          ["energy.adhesion.order=2"], reps), key)
    gamma = {v: float(j) - 10.0 for v, j in zip(values, j01)}
    thickness, length = shape["branch_thickness"], shape["branch_length_thesis"]
    write_table(ctx.out / "figure.csv", ["gamma01", "order", "thickness_mean", "thickness_sd",
                                         "length_thesis_mean", "length_thesis_sd",
                                         "length_polyline_mean", "length_polyline_sd", "n"],
                [[gamma[v], order, s["branch_thickness"][v].mean, s["branch_thickness"][v].sd,
                  s["branch_length_thesis"][v].mean, s["branch_length_thesis"][v].sd,
                  s["branch_length_mean"][v].mean, s["branch_length_mean"][v].sd,
                  s["branch_thickness"][v].n]
                 for order, s, vs in ((1, shape, values), (2, order2, ends)) for v in vs])
    g = [gamma[v] for v in values]
    plot_errorbars(ctx.out / "plot.png",
                   {"thickness": (g, [thickness[v] for v in values]),
                    "length (disc removal)": (g, [length[v] for v in values]),
                    "thickness, order 2": ([gamma[v] for v in ends],
                                           [order2["branch_thickness"][v] for v in ends])},
                   "γ01", "sites", "Fig. 6.5B–C: branch thickness and length vs γ01")
    low, high = values[0], values[-1]
    # Judged: thinner branches at low γ01 (Welch z > 2), the morphology of fig. 6.5A ("many thin
    # branches" at very low γ01), §6.2.4's mechanism ("branches may elongate and become thin")
    # and its conclusion ("thinner and longer"). The thesis is inconsistent on the length — the
    # same paragraph says "decreasing γ01 decreases the length and increases the thickness" —
    # so the length is reported, not judged (and that sentence contradicts the thickness too).
    passed = welch_greater(thickness[high], thickness[low])

    def at(s, v):
        return (f"thickness {s['branch_thickness'][v].text()}, length (disc removal) "
                f"{s['branch_length_thesis'][v].text()}, polyline "
                f"{s['branch_length_mean'][v].mean:.3g}")

    return Verdict(passed, f"γ01={gamma[low]:.0f}: {at(shape, low)}; γ01={gamma[high]:.0f}: "
                           f"{at(shape, high)} (sites); length: thesis inconsistent, not judged; "
                           f"order-2 adhesion: γ01={gamma[low]:.0f} {at(order2, low)}; "
                           f"γ01={gamma[high]:.0f} {at(order2, high)}")


# ---- chapter 3 -----------------------------------------------------------------------------

def fig_3_1(ctx: Context) -> Verdict:
    reps, mcs = (10, 300) if ctx.quick else (50, 500)
    sweep = Sweep("scenarios/ch3/single_cell_stretch.toml", {"traction.traction": ["0", "0.0025"]},
                  replicates=reps, mcs=mcs)
    # μ = 0.0025 nN/µm is the scenario's (contractile) value; 0 switches traction off.
    rows = run_sweep(ctx, "sweep", sweep)
    out = {}
    for value in ("0", "0.0025"):
        runs = [r for r in rows if r["traction.traction"] == value]
        out[value] = axial_mean_deg([final_mean(r["dir"], "orientation_deg") for r in runs])
    write_table(ctx.out / "figure.csv", ["traction", "mean_axis_deg", "resultant_R", "n"],
                [[v, out[v][0], out[v][1], reps] for v in ("0", "0.0025")])
    plot_errorbars(ctx.out / "plot.png", {"R": ([0.0, 1.0], [Stat(out["0"][1], 0, reps),
                                                            Stat(out["0.0025"][1], 0, reps)])},
                   "traction (0 = non-contractile)", "alignment R along the stretch",
                   "Fig. 3.1: orientation spread under stretch")
    # Contractile cells follow the stretch (axis within 20° of 90°, the stretch axis) with a
    # smaller spread: a resultant R above the non-contractile one by ≥ 0.15 (with n = 10 per
    # group the R of uniform angles is ≈ 0.28 ± 0.15).
    axis_ok = axial_difference_deg(out["0.0025"][0], stretch_axis_deg(0)) <= 20.0
    passed = axis_ok and out["0.0025"][1] >= out["0"][1] + 0.15
    return Verdict(passed, f"contractile: axis {out['0.0025'][0]:.0f}°, R={out['0.0025'][1]:.2f}; "
                           f"non-contractile: axis {out['0'][0]:.0f}°, R={out['0'][1]:.2f} "
                           f"(n={reps} each; stretch axis 90°)")


FIGURES = [
    Figure("2.1", "static strain, no traction", "cell length grows with λ_durotaxis; mean "
           "orientation follows stretch angle 0–180°", fig_2_1),
    Figure("2.3", "single cell vs stiffness", "area rises with E; length and eccentricity peak "
           "near 12 kPa; round at 0.5 kPa", fig_2_3),
    Figure("2.8", "single-cell MSD (fig. 2.3E, 2.8)", "dispersion coefficient biphasic in E, "
           "highest near 12 kPa: D(12) > D(0.5) > D(32) kPa (≈ 1.6×, ≈ 2.7×)", fig_2_8),
    Figure("2.4", "cell pairs (B–F)", "at 12 kPa pairs disperse slower than singles; most "
           "contacts at intermediate E; head-to-tail (obtuse) fraction well above 1/4 at "
           "12–14 kPa", fig_2_4),
    Figure("2.5", "network formation", "300×300, ~450 cells: networks at 10–12 kPa (chains "
           "at 8), clusters at 0.5–4 and 16–32 kPa", fig_2_5),
    Figure("2.6", "spheroid sprouting", "113-cell spheroid: sprouts at 10–12 kPa, intact at "
           "0.5–8 and 32 kPa", fig_2_6),
    Figure("4.2", "FA model M1: area vs stiffness",
           "area rises with E and plateaus (≈2.5× from 1 kPa to 50 kPa)", fig_4_2, ci=True),
    Figure("4.3", "FA model M2: eccentricity vs stiffness", "eccentricity biphasic in E", fig_4_3),
    Figure("4.4", "motor velocity", "faster motors spread and elongate on softer substrates",
           fig_4_4),
    Figure("4.5", "durotaxis", "cells move up a 20 Pa/µm gradient at a few µm/h; faster with "
           "steeper slope", fig_4_5),
    Figure("5.3", "Nodal gradient vs FurinA", "signal range and speed increase with FurinA and "
           "saturate; no FurinA ⇒ no signal", fig_5_3, ci=True),
    Figure("6.2", "branching over time", "compactness falls over time", fig_6_2, ci=True),
    Figure("6.3", "branching vs T", "no branching at low T", fig_6_3),
    Figure("6.4", "branching vs χ", "biphasic in χ", fig_6_4),
    Figure("6.5", "branching vs γ01", "thinner branches at low γ01 (length: the thesis is "
           "inconsistent, reported)", fig_6_5),
    Figure("3.1", "single cell under stretch", "contractile cells follow stretch angle with much "
           "smaller spread than non-contractile", fig_3_1),
]


FIGURES += FIGURES_CH3
FIGURES += FIGURES_CH7


def _figure_number(fig: Figure) -> tuple:
    """Sort key: thesis figures by number; the named chapter-7 rows ("7.cyclic") after the
    numbered ones of their chapter."""
    return tuple((int(part), "") if part.isdigit() else (10**6, part)
                 for part in fig.key.split("–")[0].split("."))


FIGURES.sort(key=_figure_number)
