#include "cellmatrix/substrate/substrate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <span>
#include <stdexcept>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {

namespace {

// The strains of element row j, element i's at out[i] (element_strain() over a row, with the
// node rows read in place).
void element_strain_row(const StructuredMesh& mesh, const double* u, int j, SymTensor2* out) {
  const double* lower = u + 2 * static_cast<std::size_t>(mesh.node(0, j));
  const double* upper = u + 2 * static_cast<std::size_t>(mesh.node(0, j + 1));
  const double scale = 1.0 / (2.0 * mesh.spacing_m);
  for (int i = 0; i < mesh.nx; ++i) out[i] = corner_strain(lower + 2 * i, upper + 2 * i, scale);
}

}  // namespace

SubstrateFields add_substrate_fields(FieldRegistry& registry, const LatticeGeometry& geometry) {
  return {&registry.add<Principal>("strain", geometry),
          &registry.add<SymTensor2>("strain_tensor", geometry),
          &registry.add<SymTensor2>("stress", geometry),
          &registry.add<double>("hydrostatic_stress", geometry, 0.0),
          &registry.add<double>("youngs_modulus", geometry, 0.0)};
}

ElementModuli moduli_view(const SiteField<double>& youngs_modulus) {
  const LatticeGeometry& g = youngs_modulus.geometry();
  return ElementModuli::view(&youngs_modulus.at(0, 0), g.stride(), g.width, g.height);
}

Substrate::Substrate(ElasticProblem problem, std::unique_ptr<LinearSolver> solver,
                     SubstrateFields fields, std::vector<double> boundary_load)
    : problem_(std::move(problem)),
      solver_(std::move(solver)),
      fields_(fields),
      boundary_load_(std::move(boundary_load)) {
  const auto dofs = static_cast<std::size_t>(problem_.mesh.dof_count());
  if (fields_.strain->geometry().width != problem_.mesh.nx ||
      fields_.strain->geometry().height != problem_.mesh.ny) {
    throw std::invalid_argument("substrate mesh does not match the lattice");
  }
  if (boundary_load_.empty()) boundary_load_.assign(dofs, 0.0);
  cell_load_.assign(dofs, 0.0);
  total_load_.assign(dofs, 0.0);
  displacement_.assign(dofs, 0.0);
  if (problem_.youngs_modulus.nx() != problem_.mesh.nx ||
      problem_.youngs_modulus.ny() != problem_.mesh.ny) {
    throw std::invalid_argument("substrate moduli do not match the mesh");
  }
  SiteField<double>& modulus = *fields_.youngs_modulus;
  if (problem_.youngs_modulus.row(0) != &modulus.at(0, 0)) {
    for (int j = 0; j < problem_.mesh.ny; ++j) {
      for (int i = 0; i < problem_.mesh.nx; ++i) modulus.at(i, j) = problem_.youngs_modulus(i, j);
    }
    problem_.youngs_modulus = moduli_view(modulus);
  }
  material_ =
      std::make_unique<LinearIsotropicMaterial>(problem_.youngs_modulus, problem_.poisson_ratio);
  for (FieldBase* stress : {static_cast<FieldBase*>(fields_.stress),
                            static_cast<FieldBase*>(fields_.hydrostatic_stress)}) {
    stress->set_on_first_read([this] {
      if (solves_ > 0) update_fields();
    });
  }
}

void Substrate::set_uniform_stress_modulus(double youngs_modulus) {
  uniform_stress_modulus_ = youngs_modulus;
  stress_material_.reset();
  if (youngs_modulus > 0.0) {
    stress_material_ = std::make_unique<LinearIsotropicMaterial>(
        ElementModuli(problem_.mesh.nx, problem_.mesh.ny, youngs_modulus), problem_.poisson_ratio);
  }
}

Substrate::~Substrate() {
  fields_.stress->set_on_first_read({});
  fields_.hydrostatic_stress->set_on_first_read({});
}

bool Substrate::stress_needed() const {
  return fields_.stress->is_read() || fields_.hydrostatic_stress->is_read();
}

const SolveReport& Substrate::solve() {
  // The solver is set up (assembled, factorised) at the first solve, so that validating a
  // scenario never pays for a factorisation.
  if (!solver_ready_) {
    const auto start = std::chrono::steady_clock::now();
    solver_->setup(problem_);
    setup_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    solver_ready_ = true;
  }
  for (std::size_t d = 0; d < total_load_.size(); ++d) {
    total_load_[d] = boundary_load_[d] + cell_load_[d];
  }
  if (hyperelastic_) {
    solve_hyperelastic();
  } else if (memory_) {
    memory_->effective_load(total_load_, effective_load_);
    last_report_ = solver_->solve(effective_load_, displacement_);
  } else {
    last_report_ = solver_->solve(total_load_, displacement_);
  }
  total_iterations_ += last_report_.iterations;
  total_seconds_ += last_report_.seconds;
  max_residual_ = std::max(max_residual_, last_report_.relative_residual);
  ++solves_;
  if (memory_) {
    const StructuredMesh& mesh = problem_.mesh;
    for (int j = 0; j < mesh.ny; ++j) {
      element_strain_row(mesh, displacement_.data(), j,
                         element_strain_.data() + static_cast<std::size_t>(j) * mesh.nx);
    }
    element_strain_current_ = true;
    memory_->advance(problem_, displacement_, element_strain_);
  }
  if (!(last_report_.relative_residual <= kUntrustedResidual)) {
    throw SolveFailed(fmt::format(
        "the substrate solve ({}) did not converge: relative residual {:.3g} after {} "
        "iterations (above {:g}); check substrate.youngs_modulus and the traction, or raise "
        "substrate.max_iterations",
        solver_->name(), last_report_.relative_residual, last_report_.iterations,
        kUntrustedResidual));
  }
  return last_report_;
}

void Substrate::solve_hyperelastic() {
  const auto start = std::chrono::steady_clock::now();
  const NewtonReport newton = hyperelastic_->solve(problem_, *solver_, total_load_, displacement_);
  last_report_ = {newton.linear_iterations, newton.relative_residual,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  if (newton.inverted && !newton.converged) {
    throw SolveFailed(fmt::format(
        "the hyperelastic substrate solve did not converge: every shorter Newton step inverted "
        "an element (J <= 0) at relative residual {:.3g} after {} Newton iterations; the "
        "traction is beyond what substrate.youngs_modulus can carry",
        newton.relative_residual, newton.newton_iterations));
  }
  if (!(newton.relative_residual <= kUntrustedResidual)) {
    throw SolveFailed(fmt::format(
        "the hyperelastic substrate solve did not converge: relative residual {:.3g} after {} "
        "Newton iterations (above {:g}); raise substrate.newton_max_iterations or check the "
        "traction",
        newton.relative_residual, newton.newton_iterations, kUntrustedResidual));
  }
}

void Substrate::set_hyperelasticity(const HyperelasticParams& params) {
  if (memory_) throw std::logic_error("a hyperelastic substrate with memory is not built");
  hyperelastic_ = std::make_unique<HyperelasticSolver>(params);
}

void Substrate::save_state(CheckpointWriter& out) const {
  out.write_string(solver_->name());
  out.write_array(boundary_load_);
  out.write_array(cell_load_);
  out.write_array(total_load_);
  out.write_array(displacement_);
  out.write(last_report_);
  out.write(total_iterations_);
  out.write(total_seconds_);
  out.write(max_residual_);
  out.write(solves_);
  out.write(static_cast<std::uint8_t>(stress_needed()));
  out.write(uniform_stress_modulus_);
  solver_->save_state(out);
  if (memory_) memory_->save_state(out);  // only with memory: elastic checkpoints keep their bytes
  if (hyperelastic_) {
    out.write(hyperelastic_->total_newton_iterations());
    out.write(hyperelastic_->max_newton_iterations());
  }
}

void Substrate::load_state(CheckpointReader& in) {
  const std::string solver = in.read_string();
  if (solver != solver_->name()) {
    in.fail("the substrate solver is '" + solver + "', this simulation's '" +
            std::string(solver_->name()) + "'");
  }
  in.read_array_into(std::span<double>(boundary_load_));
  in.read_array_into(std::span<double>(cell_load_));
  in.read_array_into(std::span<double>(total_load_));
  in.read_array_into(std::span<double>(displacement_));
  last_report_ = in.read<SolveReport>();
  total_iterations_ = in.read<int>();
  total_seconds_ = in.read<double>();
  max_residual_ = in.read<double>();
  solves_ = in.read<int>();
  // Whether stresses were computed is decided by the readers of the simulation the checkpoint
  // is loaded into (built from the same scenario); the byte stays for the format.
  (void)in.read<std::uint8_t>();
  set_uniform_stress_modulus(in.read<double>());
  solver_->load_state(in);
  if (memory_) memory_->load_state(in);
  element_strain_current_ = false;  // the displacement is restored, its strains are not
  if (hyperelastic_) {
    const auto total = in.read<long long>();
    hyperelastic_->set_counters(total, in.read<int>());
  }
}

void Substrate::set_viscoelasticity(const ViscoelasticParams& params) {
  memory_.reset();
  if (hyperelastic_ && params.rheology != Rheology::kElastic && params.relaxation_time_s != 0.0) {
    throw std::logic_error("a hyperelastic substrate with memory is not built");
  }
  // τ = 0 has no memory: exactly the elastic substrate (same bits, no extra work).
  if (params.rheology == Rheology::kElastic || params.relaxation_time_s == 0.0) return;
  memory_ = std::make_unique<ViscoelasticMemory>(params, problem_);
  effective_load_.assign(displacement_.size(), 0.0);
  element_strain_.assign(static_cast<std::size_t>(problem_.mesh.nx) * problem_.mesh.ny, {});
  element_strain_current_ = false;
}

void Substrate::update_fields() {
  const StructuredMesh& mesh = problem_.mesh;
  const LatticeGeometry& geometry = fields_.strain->geometry();
  const bool stress_needed = this->stress_needed();
  const Material& material = stress_material();
  std::span<SymTensor2> strain_tensors = fields_.strain_tensor->values();
  std::span<Principal> principal = fields_.strain->values();
  for (int j = 0; j < mesh.ny; ++j) {
    const SiteIndex first = geometry.index(0, j);
    SymTensor2* row = strain_tensors.data() + first;
    if (memory_ && element_strain_current_) {  // the memory's update computed them already
      std::copy_n(element_strain_.data() + static_cast<std::size_t>(j) * mesh.nx, mesh.nx, row);
    } else {
      element_strain_row(mesh, displacement_.data(), j, row);
    }
    Principal* principal_row = principal.data() + first;
    for (int i = 0; i < mesh.nx; ++i) principal_row[i] = principal_of(row[i]);
    if (!stress_needed) continue;
    for (int i = 0; i < mesh.nx; ++i) {
      const SiteIndex site = first + i;
      SymTensor2 stress =
          hyperelastic_
              ? element_cauchy_stress(hyperelastic_->params(), mesh, problem_.youngs_modulus(i, j),
                                      problem_.poisson_ratio, displacement_, i, j)
              : material.stress(row[i], i, j);
      if (memory_) {
        const SymTensor2& viscous = memory_->viscous_stress(static_cast<std::size_t>(i) +
                                                            static_cast<std::size_t>(j) * mesh.nx);
        stress = {stress.xx + viscous.xx, stress.yy + viscous.yy, stress.xy + viscous.xy};
      }
      (*fields_.stress)[site] = stress;
      (*fields_.hydrostatic_stress)[site] = std::max(0.0, 0.5 * (stress.xx + stress.yy));
    }
  }
}

}  // namespace cellmatrix
