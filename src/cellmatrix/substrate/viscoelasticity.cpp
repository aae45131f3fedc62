#include "cellmatrix/substrate/viscoelasticity.hpp"

#include <stdexcept>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

SymTensor2 scaled_difference(double factor, const SymTensor2& a, const SymTensor2& b) {
  return {factor * (a.xx - b.xx), factor * (a.yy - b.yy), factor * (a.xy - b.xy)};
}

}  // namespace

ViscoelasticMemory::ViscoelasticMemory(ViscoelasticParams params, const ElasticProblem& problem)
    : params_(params),
      unit_stiffness_(unit_element_stiffness(problem.poisson_ratio)),
      beta_(params.relaxation_time_s / (params.relaxation_time_s + params.time_step_s)) {
  if (params_.rheology == Rheology::kElastic) {
    throw std::invalid_argument("viscoelastic memory: an elastic substrate has none");
  }
  const auto dofs = static_cast<std::size_t>(problem.mesh.dof_count());
  const auto elements = static_cast<std::size_t>(problem.mesh.nx) * problem.mesh.ny;
  stiffness_times_u_.assign(dofs, 0.0);
  maxwell_force_.assign(params_.rheology == Rheology::kZener ? dofs : 0, 0.0);
  scratch_.assign(dofs, 0.0);
  elastic_stress_.assign(elements, {});
  viscous_stress_.assign(elements, {});
}

void ViscoelasticMemory::effective_load(std::span<const double> load, std::span<double> out) const {
  if (params_.rheology == Rheology::kKelvinVoigt) {
    // (f + (τ/Δt) K uⁿ) / (1 + τ/Δt)
    const double ratio = params_.relaxation_time_s / params_.time_step_s;
    const double scale = 1.0 / (1.0 + ratio);
    for (std::size_t d = 0; d < load.size(); ++d) {
      out[d] = scale * (load[d] + ratio * stiffness_times_u_[d]);
    }
    return;
  }
  // Zener: (f − β pⁿ + βκ K uⁿ) / (1 + βκ)
  const double bk = beta_ * params_.maxwell_modulus_ratio;
  const double scale = 1.0 / (1.0 + bk);
  for (std::size_t d = 0; d < load.size(); ++d) {
    out[d] = scale * (load[d] - beta_ * maxwell_force_[d] + bk * stiffness_times_u_[d]);
  }
}

void ViscoelasticMemory::advance(const ElasticProblem& problem,
                                 std::span<const double> displacement,
                                 std::span<const SymTensor2> element_strain) {
  apply_stiffness(problem, unit_stiffness_, displacement, scratch_);
  const double kappa = params_.maxwell_modulus_ratio;
  if (params_.rheology == Rheology::kZener) {
    for (std::size_t d = 0; d < scratch_.size(); ++d) {
      maxwell_force_[d] =
          beta_ * (maxwell_force_[d] + kappa * (scratch_[d] - stiffness_times_u_[d]));
    }
  }
  stiffness_times_u_.swap(scratch_);
  const double ratio = params_.relaxation_time_s / params_.time_step_s;
  const int nx = problem.mesh.nx;
  for (std::size_t k = 0; k < elastic_stress_.size(); ++k) {
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx));
    const int j = static_cast<int>(k / static_cast<std::size_t>(nx));
    const SymTensor2 stress =
        plane_stress(element_strain[k], problem.youngs_modulus(i, j), problem.poisson_ratio);
    if (params_.rheology == Rheology::kKelvinVoigt) {
      viscous_stress_[k] = scaled_difference(ratio, stress, elastic_stress_[k]);
    } else {
      const SymTensor2 change = scaled_difference(kappa, stress, elastic_stress_[k]);
      SymTensor2& q = viscous_stress_[k];
      q = {beta_ * (q.xx + change.xx), beta_ * (q.yy + change.yy), beta_ * (q.xy + change.xy)};
    }
    elastic_stress_[k] = stress;
  }
}

void ViscoelasticMemory::save_state(CheckpointWriter& out) const {
  out.write_array(stiffness_times_u_);
  out.write_array(maxwell_force_);
  out.write_array(elastic_stress_);
  out.write_array(viscous_stress_);
}

void ViscoelasticMemory::load_state(CheckpointReader& in) {
  in.read_array_into(std::span<double>(stiffness_times_u_));
  in.read_array_into(std::span<double>(maxwell_force_));
  in.read_array_into(std::span<SymTensor2>(elastic_stress_));
  in.read_array_into(std::span<SymTensor2>(viscous_stress_));
}

}  // namespace cellmatrix
