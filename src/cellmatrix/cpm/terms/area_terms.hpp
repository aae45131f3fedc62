// Energy terms that depend on each cell's area alone: H = Σ_{σ ≥ 1} f_τ(σ)(a(σ), A(σ)).
//
//   area_absolute          f = λ·(a − A)²                  thesis eq. 1.1, 6.7 (ch. 6: λ = 50)
//   area_relative          f = λ·((a − A)/A)²              thesis eq. 2.1, 3.1 (λ = 500, A = 50)
//   compression            f = λ·a²                        thesis eq. 4.2 (λ = 2e-4)
//   cell_matrix_adhesion   f = −λ_C·a/(A_h + a)            thesis eq. 4.2 (λ_C = 600, A_h = 1000)
//
// a: area in sites, A: target area in sites (per cell, from its kind's `target_area`),
// λ, λ_C: energy units (per kind); A_h: sites (per kind). The medium has no such energy.
// A copy changes two areas by ±1, so ΔH = f(a_s + 1) − f(a_s) + f(a_t − 1) − f(a_t).
//
//   [energy.area]
//   type = "area_relative"
//   lambda = 500            # or per kind: { endothelial = 500, other = 250 }
#pragma once

#include <string_view>
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

struct AbsoluteAreaLaw {
  static constexpr std::string_view kName = "area_absolute";
  std::vector<double> lambda;  // per kind
  double operator()(KindId k, double a, double target) const {
    const double d = a - target;
    return lambda[k] * d * d;
  }
};

struct RelativeAreaLaw {
  static constexpr std::string_view kName = "area_relative";
  std::vector<double> lambda;
  double operator()(KindId k, double a, double target) const {
    const double d = (a - target) / target;
    return lambda[k] * d * d;
  }
};

struct CompressionLaw {
  static constexpr std::string_view kName = "compression";
  std::vector<double> lambda;
  double operator()(KindId k, double a, double /*target*/) const { return lambda[k] * a * a; }
};

struct CellMatrixAdhesionLaw {
  static constexpr std::string_view kName = "cell_matrix_adhesion";
  std::vector<double> lambda;     // λ_C per kind
  std::vector<double> half_area;  // A_h per kind, sites
  double operator()(KindId k, double a, double /*target*/) const {
    return -lambda[k] * a / (half_area[k] + a);
  }
};

template <class Law>
class CellAreaTerm final : public EnergyTerm {
 public:
  explicit CellAreaTerm(Law law) : law_(std::move(law)) {}
  std::string_view name() const override { return Law::kName; }

  double delta_energy(const CopyAttempt& attempt, const CpmState& state) const override {
    const CellRegistry& cells = state.cells();
    double delta = 0.0;
    if (attempt.source_cell != kMediumCell) delta += change(cells, attempt.source_cell, +1.0);
    if (attempt.target_cell != kMediumCell) delta += change(cells, attempt.target_cell, -1.0);
    return delta;
  }

  double total_energy(const CpmState& state) const override {
    const CellRegistry& cells = state.cells();
    double total = 0.0;
    for (CellId c = 1; c < cells.cell_count(); ++c) {
      total += law_(cells.kind(c), static_cast<double>(cells.area(c)), cells.target_area(c));
    }
    return total;
  }

 private:
  double change(const CellRegistry& cells, CellId c, double step) const {
    const KindId k = cells.kind(c);
    const double a = static_cast<double>(cells.area(c));
    const double target = cells.target_area(c);
    return law_(k, a + step, target) - law_(k, a, target);
  }

  Law law_;
};

}  // namespace cellmatrix
