// The compliant substrate (thesis §2.4.2, §3.4.2, §4.4.4): loads in, displacements, strains
// and stresses out, as named lattice fields. It knows nothing about cells.
//
// Per MCS: set_loads() (nodal forces, N per metre of thickness), solve() (K is assembled and
// factorised once; the substrate is taken undeformed each MCS unless it has memory, see
// set_viscoelasticity; iterative solvers warm-start from the previous solution), then
// update_fields() writes, for every site/element:
//   strain            Principal     principal strains ε₁ ≥ ε₂ and directions (eq. 3.3–3.5)
//   strain_tensor     SymTensor2    (ε_xx, ε_yy, ε_xy)
//   stress            SymTensor2    σ = D ε with the element's own E (Pa), if read
//   hydrostatic_stress double       max(0, (σ_xx + σ_yy)/2) (eq. 4.12), Pa, if read
//   youngs_modulus    double        E of the element, Pa (constant unless remodelled; the
//                                   one storage of E: the problem and the solvers view it,
//                                   ElementModuli)
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/substrate/hyperelastic.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"
#include "cellmatrix/substrate/material.hpp"
#include "cellmatrix/substrate/viscoelasticity.hpp"

namespace cellmatrix {

struct SubstrateFields {
  SiteField<Principal>* strain;
  SiteField<SymTensor2>* strain_tensor;
  SiteField<SymTensor2>* stress;
  SiteField<double>* hydrostatic_stress;
  SiteField<double>* youngs_modulus;
};

// Creates the substrate's fields in `registry` (names above).
SubstrateFields add_substrate_fields(FieldRegistry& registry, const LatticeGeometry& geometry);
// The moduli of a substrate as a view of its youngs_modulus field (element (i, j) = site (i, j)).
ElementModuli moduli_view(const SiteField<double>& youngs_modulus);

// The residual above which a solve is refused: 1e-2, a hundred times what the least accurate
// shipped solver setting leaves (jacobi_pcg's original rule, ≈ 1e-4 on the 300² network).
inline constexpr double kUntrustedResidual = 1e-2;

struct SolveFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Substrate {
 public:
  // `problem` must match the lattice (mesh nx × ny = lattice width × height). Its moduli end
  // up in the youngs_modulus field, which the problem then views (one storage of E): a
  // problem that already views that field (build_substrate) is taken as it is, one that owns
  // its values has them copied into the field.
  Substrate(ElasticProblem problem, std::unique_ptr<LinearSolver> solver, SubstrateFields fields,
            std::vector<double> boundary_load);
  // The fields' first-read hooks point here: a substrate stays where it was built.
  Substrate(const Substrate&) = delete;
  ~Substrate();  // clears the first-read hooks of the fields, which may outlive it
  Substrate& operator=(const Substrate&) = delete;

  // Nodal loads from cells (two entries per node); the boundary load (stretch) is added.
  std::vector<double>& cell_load() { return cell_load_; }
  // A new boundary load (a changed stretch between MCS), used from the next solve on; saved in
  // checkpoints with the other loads.
  void set_boundary_load(std::vector<double> load) { boundary_load_ = std::move(load); }
  const std::vector<double>& boundary_load() const { return boundary_load_; }
  // Solves K u = f. Throws SolveFailed when the relative residual is not finite or above
  // kUntrustedResidual: a displacement that far from solving the problem is not a result
  // (E or the traction out of the solver's reach, too few iterations).
  const SolveReport& solve();
  // Writes the strain fields, and the stress fields when something reads them (a term, a
  // phase or an output took `stress` or `hydrostatic_stress` with FieldRegistry::read):
  // stresses cost as much as the strains and only some models use them. A first reader that
  // arrives after a solve gets the fields refreshed at once.
  void update_fields();
  bool stress_needed() const;
  // Stresses with one Young's modulus for every element (the original code's behaviour on
  // gradient substrates, model-spec §3) instead of each element's own; 0 = own E.
  // The stresses then come from a linear isotropic material of that uniform E.
  void set_uniform_stress_modulus(double youngs_modulus);
  // The elements' constitutive law (linear isotropic, viewing the youngs_modulus field), and the
  // one the stress fields use (the same unless set_uniform_stress_modulus).
  const Material& material() const { return *material_; }
  const Material& stress_material() const {
    return stress_material_ ? *stress_material_ : *material_;
  }

  // A substrate with memory (viscoelasticity.hpp): from the next solve on, each solve
  // advances the viscoelastic law by one MCS, and the stress fields add the viscous stress.
  // Elastic (the default) = the thesis's substrate, undeformed again every MCS.
  void set_viscoelasticity(const ViscoelasticParams& params);
  const ViscoelasticMemory* viscoelasticity() const { return memory_.get(); }
  // A hyperelastic, strain-stiffening matrix (hyperelastic.hpp): from the next solve on, each
  // solve is a Newton solve of f_int(u) = f preconditioned by the linear solver on the
  // small-strain K, and the stress fields are the Cauchy stress. Not combined with memory.
  void set_hyperelasticity(const HyperelasticParams& params);
  const HyperelasticSolver* hyperelasticity() const { return hyperelastic_.get(); }
  // The youngs_modulus field was changed (matrix remodelling): the solver is set up again
  // (assembly, hierarchy or factor) at the next solve, warm-started from the last displacement.
  void moduli_changed() { solver_ready_ = false; }

  const ElasticProblem& problem() const { return problem_; }
  const std::vector<double>& displacement() const { return displacement_; }
  const std::vector<double>& total_load() const { return total_load_; }
  const LinearSolver& solver() const { return *solver_; }
  const SolveReport& last_report() const { return last_report_; }
  // Accumulated over all solves: iterations, seconds; the largest residual seen.
  int total_iterations() const { return total_iterations_; }
  double total_solve_seconds() const { return total_seconds_; }
  double max_residual() const { return max_residual_; }
  int solves() const { return solves_; }
  double setup_seconds() const { return setup_seconds_; }  // assembly + factorisation

  // Checkpoints: loads, the displacement (the iterative solvers' warm start), the counters
  // and the solver's own state. The factorisation is not saved: a restored substrate sets its
  // solver up again at the next solve.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  void solve_hyperelastic();
  ElasticProblem problem_;
  std::unique_ptr<LinearSolver> solver_;
  SubstrateFields fields_;
  std::vector<double> boundary_load_;
  std::vector<double> cell_load_;
  std::vector<double> total_load_;
  std::vector<double> displacement_;
  SolveReport last_report_;
  int total_iterations_ = 0;
  double total_seconds_ = 0.0;
  double max_residual_ = 0.0;
  int solves_ = 0;
  double uniform_stress_modulus_ = 0.0;  // 0: stresses from material_
  std::unique_ptr<Material> material_;
  std::unique_ptr<Material> stress_material_;         // the uniform-E material, if set
  std::unique_ptr<ViscoelasticMemory> memory_;        // null: elastic
  std::unique_ptr<HyperelasticSolver> hyperelastic_;  // null: linear
  std::vector<double> effective_load_;                // the load of the solve with memory
  std::vector<SymTensor2> element_strain_;            // scratch of the memory's update
  bool element_strain_current_ = false;               // element_strain_ is that of displacement_
  bool solver_ready_ = false;
  double setup_seconds_ = 0.0;
};

}  // namespace cellmatrix
