// Focal adhesions: force build-up on the nodes and catch–slip integrin clusters on the sites
// (thesis ch. 4, §4.4.2–4.4.3, eq. 4.8, 4.10, 4.11, table 4.1; model-spec §5).
//
// State. Per cell site x: the cluster size N(x) (bound integrins, in units of
// `integrin_unit`), kept in the SiteField<double> "adhesion_size" (0 on medium sites). Per
// node (index i + j·(nx+1), the site corners, see substrate/elastic_problem.hpp): the stall
// force F_s, the built-up force F and the carried-over force F₀, all in N per metre of
// substrate thickness (N/m, the units of traction/ and of the per-unit-thickness FEM). Per
// cell σ: ΣN(σ) over its sites and the free pool N_a(σ) = max(0, N_m − ΣN(σ)).
//
// Force build-up (eq. 4.8), per node over the MCS, t ∈ [0, t_FA]:
//   F(t) = F_s + (F₀ − F_s)·exp(−t/t_k),   t_k = |F_s| / (v₀·K_xx)                  [s]
// K_xx the node's diagonal stiffness entry (x DOF of stiffness_diagonal(); per unit
// thickness, N/m², so t_k = (N/m)/((m/s)·(N/m²)) is in s; K_yy = K_xx on the square mesh).
// F₀ is F at the end of the previous MCS. The relaxation is evaluated exactly by both
// integrators: F(t + Δt) = F_s + (F(t) − F_s)·exp(−Δt/t_k) with the factor computed once per
// node per MCS. A node with F_s = 0 has t_k = 0 and F = 0 after the first sub-step.
//
// Tension on a site (model-spec §5; the thesis's φ = |F|/Δx² is not what the code does):
//   φ(x) = |¼ Σ_corners F| · t · 10¹² / integrin_unit                                [pN]
// the mean of the site's four corner forces times the thickness t (back from N/m to N), in
// pN, divided by the integrin unit so that φ/N (pN per bond) does not depend on the unit.
//
// Cluster growth (eq. 4.10–4.11), per cell site with N > 0:
//   dN/dt = γ·N_a·(1 − N/N_b)·1[N < N_b] − k_off(φ/N)·N                             [1/s]
//   k_off(f) = exp(f − φ_s) + exp(−(f − φ_c))       (f = φ/N in pN per bond)          [1/s]
// clipped at N = 0. N_a is the cell's pool, shared by all its sites, so growth never draws
// more than the pool holds (ΣN + N_a = N_m while ΣN ≤ N_m). A site with N = 0 is empty: it
// neither grows nor decays until a CPM extension or a re-seeding gives it N₀ again (thesis:
// "if N(x) = 0 … we set N(x) = N₀, such that degraded focal adhesions have the potential to
// grow again"; at N → 0⁺ with φ > 0 the decay N·exp(φ/N) diverges).
// The off-rate has its minimum 2·exp((φ_c − φ_s)/2) at f = (φ_s + φ_c)/2: 0.305/s with the
// original's φ_s = 7.78 (slip), φ_c = 4.02 (catch); table 4.1 prints the labels swapped, which
// gives 13.1/s (CatchSlipLabels::kThesisTable reproduces the literal table).
//
// One MCS (advance_mcs): n = t_FA/Δt_FA coupled sub-steps of force build-up and growth.
//  * kExplicitEuler (original): N_{k+1} = max(0, N_k + Δt·g(N_k, N_a,k, φ(F(kΔt)))), all
//    sites of a cell from the pool at the start of the sub-step; if the sub-step's growth
//    would exceed the pool (only when Δt·γ·Σ(1 − N/N_b) > 1, never at the original's
//    Δt = 0.01 s) it is scaled down to the pool. Stable for Δt·k_off < 2 and
//    Δt·γ·Σ(1 − N/N_b) < 2 (k_off(0) = 55.7/s: Δt < 0.036 s).
//  * kExponential: the exact force relaxation above and backward Euler for the clusters,
//    N_{k+1} = N_k + Δt·g(N_{k+1}, N_a,k+1, φ(F((k+1)Δt))), with the pool implicit too:
//    N_a,k+1 = N_m − ΣN_{k+1}. Per site a safeguarded Newton solve (the backward-Euler
//    residual is convex on (0, N_b]: monotone convergence to the root continuing N_k, or
//    rupture to 0 when the slip branch has no root), per cell a safeguarded Newton solve for
//    the pool (ΣN_{k+1} is monotone in the pool). Stable for any Δt; a sub-step costs ≈ 7×
//    an explicit one (≈ 5 exp() per site), so it pays off from Δt ≈ 0.1 s.
//
// The original's extras (model-spec §5), each an option:
//  (a) scale_carried_force: at the first sub-step F₀ is multiplied by the fraction of the
//      node's four sites with N > N₀ (force lost where adhesions broke). Original: on.
//  (b) require_both_stall_components: a node whose stall force has a zero x or y component
//      gets F = 0 (the original tests `Fx != 0 & Fy != 0`, meant `|`). A bug: off.
//  (c) carry_force_before_last_step: F(t_FA − Δt_FA) (t = 9.99 s) instead of F(t_FA) is
//      what the MCS ends with (for the FEM and as the next F₀); the original's sub-step k
//      evaluates t = k·Δt, k = 0 … n−1. Original: on.
// Re-seeding (reseed(), after the CPM step):
//  * ReseedRule::kThesis: at the end of advance_mcs every N < N₀ is set to 0; reseed() gives
//    every empty cell site N₀ (random order when the pool is short).
//  * ReseedRule::kOriginal: never zeroing; per cell m = #(sites with N < empty_below), and m
//    distinct random cell sites among those with N < N₀ are raised to N₀.
// Every N₀ handed out (extension, re-seeding, initialise) is limited by the cell's pool.
//
// CPM bookkeeping (on_copy_accepted): a retraction of x′ sets N(x′) = 0 (ΣN falls, the pool
// grows); an extension into x′ sets N(x′) = min(N₀, N_a) of the extending cell.
//
// Cost: the sub-step loops run over compact lists of the cells' sites and nodes (structure of
// arrays, four corner slots per site), one exp per site and sub-step (explicit: the inline
// portable_exp of core/portable_exp.hpp, so that the loop vectorizes, in an AVX2 build chosen
// at run time with the same bits as the baseline's), no allocation after the first MCS; the
// lattice is scanned once per MCS to build the lists.
// Measured (200×200, 317-site disc, 1000 explicit sub-steps): ≈ 4.5 ms per MCS; backward
// Euler: 35 ms at Δt = 0.01 s, 6 ms at 0.1 s, 0.7 ms at 1 s.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/core/random.hpp"
#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/cpm/copy_attempt.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

inline constexpr std::string_view kAdhesionSizeField = "adhesion_size";

// Creates the adhesion fields in `registry`: "adhesion_size" (SiteField<double>, N per site
// in units of integrin_unit, initially 0). Returns it.
SiteField<double>& add_adhesion_fields(FieldRegistry& registry, const LatticeGeometry& geometry);

enum class FaIntegrator { kExplicitEuler, kExponential };
enum class ReseedRule { kThesis, kOriginal };
// kOriginal: slip_tension_pn is φ_s and catch_tension_pn is φ_c. kThesisTable: the labels of
// table 4.1 read literally, i.e. the two values exchanged.
enum class CatchSlipLabels { kOriginal, kThesisTable };

struct FocalAdhesionParams {
  double fa_time_s = 10.0;       // t_FA: growth time per MCS, s (table 4.1)
  double fa_time_step_s = 0.01;  // Δt_FA: sub-step, s (table 4.1); t_FA/Δt_FA must be whole
  double motor_velocity_m_per_s = 1e-7;  // v₀, m/s (original VISC; table 4.1: 100 nm/s)
  double growth_rate_per_s = 0.01;       // γ, 1/s (original 0.01; table 4.1: 0.05)
  // Integrins per unit of N. Original 100 (N₀ = 50, N_b = 390, N_h = 200, N_m = 1e5 units);
  // thesis unscaled 1 (N₀ = 5000, N_b = 39062, N_m = 8e6). φ is divided by it (φ/N fixed).
  double integrin_unit = 100.0;
  double nascent_size = 50.0;       // N₀, units: nascent adhesion (table 4.1: 5000)
  double max_size = 390.0;          // N_b, units: capacity of one site (table: 39062)
  double half_size = 200.0;         // N_h, units: yield saturation (eq. 4.3; not used here)
  double max_bound_per_cell = 1e5;  // N_m, units: integrins per cell (table: 8e6)
  double slip_tension_pn = 7.78;    // φ_s, pN per bond (original; table 4.1 "catch" 7.76)
  double catch_tension_pn = 4.02;   // φ_c, pN per bond (original; table 4.1 "slip" 4.02)
  CatchSlipLabels labels = CatchSlipLabels::kOriginal;
  double thickness_m = 1e-6;  // t, m: must equal the traction model's thickness (orig. 1 µm)
  double empty_below = 1.0;   // units: kOriginal re-seeding counts sites with N below it
  FaIntegrator integrator = FaIntegrator::kExplicitEuler;
  ReseedRule reseed = ReseedRule::kOriginal;
  bool scale_carried_force = true;             // (a), original
  bool require_both_stall_components = false;  // (b), the original's bug; off
  bool carry_force_before_last_step = true;    // (c), original

  int substeps() const;  // t_FA / Δt_FA
  double slip() const {
    return labels == CatchSlipLabels::kOriginal ? slip_tension_pn : catch_tension_pn;
  }
  double catch_tension() const {
    return labels == CatchSlipLabels::kOriginal ? catch_tension_pn : slip_tension_pn;
  }
  // pN per unit of N, per (N/m) of mean corner force: t · 10¹² / integrin_unit.
  double tension_factor() const { return thickness_m * 1e12 / integrin_unit; }
};

// The FA-CPM-FEM code's values and switches (the defaults above).
FocalAdhesionParams original_fa_params();
// Thesis text and table 4.1, unscaled (integrin_unit 1, γ = 0.05/s, N₀ = 5000, N_b = 39062,
// N_m = 8e6, N_h = 2e4 (the original's 200 units; the table has none), φ_s = 7.76 and
// φ_c = 4.02 read with the original's labels, t = 10 µm), no original extras (a)–(c),
// thesis re-seeding, explicit Euler.
FocalAdhesionParams thesis_fa_params();
// Throws std::invalid_argument naming the first offending field.
void validate(const FocalAdhesionParams& params);

// k_off(f) = exp(f − φ_s) + exp(−(f − φ_c)), f in pN per bond (eq. 4.11), 1/s.
double catch_slip_off_rate(double tension_per_bond_pn, double slip_pn, double catch_pn);

struct CellAdhesionSummary {
  CellId cell = 0;
  std::int64_t sites = 0;
  std::int64_t mature_sites = 0;  // N > N₀
  double total = 0.0;             // ΣN, units
  double pool = 0.0;              // N_a, units
  // Sites by N: bin b counts N in [b·w, (b+1)·w), w = N_b/bins; the last bin also N ≥ N_b.
  std::vector<std::int64_t> histogram;
};

// The explicit sub-step's site loop is built for the x86-64 baseline and for AVX2 (the same
// bits); models constructed after this call use the build asked for (automatic: AVX2 where
// the CPU has it). For tests; asking for AVX2 where it is not available makes the
// constructor throw (cpu_has_avx2() of core/cpu_features.hpp says whether it is).
void force_focal_adhesion_kernels(KernelChoice kernels);

class FocalAdhesionModel {
 public:
  // stiffness_diagonal: K's diagonal per DOF (2 per node, substrate's stiffness_diagonal()).
  // adhesion_size: the "adhesion_size" field of this lattice (kept by reference).
  FocalAdhesionModel(FocalAdhesionParams params, const Lattice& lattice,
                     SiteField<double>& adhesion_size, std::span<const double> stiffness_diagonal);

  const FocalAdhesionParams& params() const { return params_; }

  // Initial condition: N = N₀ on every cell site (pool-limited, random order if short), 0
  // elsewhere; all forces 0.
  void initialise(const CpmState& state, RandomStream& random);

  // Step (2) of the MCS: t_FA of coupled force build-up and cluster growth. stall_force:
  // F_s per node, N/m ((nx+1)(ny+1) entries; only nodes at corners of cell sites are used).
  void advance_mcs(const CpmState& state, std::span<const Vec2> stall_force);

  // One accepted CPM copy (before or after CpmState::copy_site).
  void on_copy_accepted(const CopyAttempt& attempt);

  // Step (5), after the CPM MCS: re-seeding by params().reseed.
  void reseed(const CpmState& state, RandomStream& random);

  // Per node, N/m: F at the end of the last MCS (for the FEM and the next F₀), the stall force
  // and the (scaled) carried-over force F₀ that MCS used; zero away from cells.
  std::span<const Vec2> force() const { return force_; }
  std::span<const Vec2> stall_force() const { return stall_; }
  std::span<const Vec2> carried_force() const { return carried_; }
  // Replaces F (e.g. restoring a checkpoint, or a test's F₀).
  void set_force(std::span<const Vec2> force);

  // ΣN and N_a of a cell, units (a cell never seen: 0 and N_m); and both per CellId.
  double bound_total(CellId cell) const;
  double free_pool(CellId cell) const;
  std::span<const double> bound_totals() const { return total_; }
  std::span<const double> free_pools() const { return pool_; }

  std::vector<CellAdhesionSummary> summarise(const CpmState& state, int bins) const;

  // Checkpoints: the node forces, the per-cell totals and pools (kept incrementally by
  // on_copy_accepted, so a recount could differ in the last bits), the nodes to clear next
  // MCS and the compact lists of the last MCS. N itself is the "adhesion_size" field, saved
  // with the other fields. Only the scan scratch is left out (cleared before every use).
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  void ensure_cell(CellId cell);
  void set_total(CellId cell, double total);
  void build_lists(const CpmState& state);
  void prepare_forces(std::span<const Vec2> stall_force);
  void relax_forces();
  void select_kernels();
  void explicit_substep(double dt);
  void implicit_substep(double dt);
  void finish_mcs(bool carried_last_step_force);
  void collect_cell_sites(const CpmState& state);

  FocalAdhesionParams params_;
  int nx_;
  int ny_;
  SiteField<double>& size_;
  std::vector<double> stiffness_xx_;  // per node

  std::vector<Vec2> force_;    // per node
  std::vector<Vec2> stall_;    // per node
  std::vector<Vec2> carried_;  // per node
  std::vector<double> total_;  // per cell
  std::vector<double> pool_;   // per cell

  // Compact lists of the current MCS. Sites are grouped by cell: segment s holds the sites
  // segment_begin_[s] .. segment_begin_[s+1] of cell segment_cell_[s].
  std::vector<SiteIndex> site_index_;
  std::vector<double> n_;
  std::vector<std::int32_t> corner_;  // 4 compact node slots per site
  std::vector<CellId> segment_cell_;
  std::vector<std::int32_t> segment_begin_;
  std::vector<double> free_capacity_;  // per segment: Σ(1 − N/N_b)₊ over non-empty sites
  std::vector<std::int32_t> node_id_;
  std::vector<double> fx_, fy_, fsx_, fsy_, decay_;
  bool avx2_kernels_ = false;                // the explicit sub-step's build (select_kernels())
  std::vector<double> last_fx_, last_fy_;    // F(t_FA − Δt) for option (c), implicit path
  std::vector<double> phi_, trial_, slope_;  // implicit scratch, per site
  std::vector<double> start_decay_, start_slope_;
  std::vector<std::int32_t> node_slot_;       // per node: compact slot or −1
  std::vector<std::int32_t> previous_nodes_;  // nodes written by the last MCS

  // Scratch for scans (re-seeding, list building).
  std::vector<std::int32_t> cell_count_;
  std::vector<SiteIndex> scan_sites_;
  std::vector<CellId> scan_cells_;
  std::vector<std::int32_t> scan_xy_;
  std::vector<SiteIndex> candidates_;
};

}  // namespace cellmatrix
