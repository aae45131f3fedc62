#include "cellmatrix/scenario/adhesions_section.hpp"

#include <stdexcept>

#include "cellmatrix/core/stream_ids.hpp"

namespace cellmatrix {

const ObjectSpec& adhesions_spec() {
  static const ObjectSpec s{
      "adhesions",
      "focal adhesions: force build-up (eq. 4.8) and catch–slip integrin clusters (eq. 4.10–4.11)",
      {make_param("preset", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"original\"",
                  "parameter set: the original FA-CPM-FEM code's (figures) or the thesis text's",
                  {"original", "thesis"}),
       make_param("motor_velocity", ParamType::kReal, "nm/s", 1e-6, std::nullopt, "100",
                  "v₀, myosin motor velocity (fig. 4.4: 10, 100, 1000)"),
       make_param("growth_rate", ParamType::kReal, "1/s", 0.0, std::nullopt, "0",
                  "γ, integrin binding rate; 0 = the preset's (original 0.01, thesis 0.05)"),
       make_param(
           "integrator", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"explicit_euler\"",
           "sub-step integrator: explicit Euler (original) or exponential (stable for large Δt)",
           {"explicit_euler", "exponential"}),
       make_param("fa_time", ParamType::kReal, "s", 1e-6, std::nullopt, "10",
                  "t_FA, adhesion time per MCS (1 MCS = t_FA)"),
       make_param("fa_time_step", ParamType::kReal, "s", 1e-6, std::nullopt, "0.01",
                  "Δt_FA, sub-step (t_FA/Δt_FA must be a whole number)"),
       make_param("max_bound_per_cell", ParamType::kReal, "integrin units", 0.0, std::nullopt, "0",
                  "N_m, integrins per cell; 0 = the preset's (original 1e5; durotaxis runs 1e7)"),
       make_param("reseed", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"preset\"",
                  "nascent-adhesion re-seeding rule: the preset's, the original's or the thesis's",
                  {"preset", "original", "thesis"}),
       make_param("stall_reinforcement", ParamType::kReal, "1", 0.0, std::nullopt, "0",
                  "λ_s of eq. 4.14: F_s·(1 + λ_s·⟨g/(σ_h + g)⟩) (fig. 4.12: 5); 0 = off"),
       make_param("stall_stress_half", ParamType::kReal, "Pa", 1e-9, std::nullopt, "5000",
                  "σ_h of eq. 4.14")}};
  return s;
}

FocalAdhesionParams adhesion_params_from(const ParamValues& v) {
  FocalAdhesionParams p = v.text("preset") == "thesis" ? thesis_fa_params() : original_fa_params();
  p.motor_velocity_m_per_s = v.real("motor_velocity") * 1e-9;
  if (v.real("growth_rate") > 0) p.growth_rate_per_s = v.real("growth_rate");
  p.integrator = v.text("integrator") == "exponential" ? FaIntegrator::kExponential
                                                       : FaIntegrator::kExplicitEuler;
  p.fa_time_s = v.real("fa_time");
  p.fa_time_step_s = v.real("fa_time_step");
  if (v.real("max_bound_per_cell") > 0) p.max_bound_per_cell = v.real("max_bound_per_cell");
  if (const std::string rule = v.text("reseed"); rule != "preset") {
    p.reseed = rule == "thesis" ? ReseedRule::kThesis : ReseedRule::kOriginal;
  }
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw v.error("fa_time_step", e.what());
  }
  return p;
}

void add_adhesions(const Scenario& s, SimulationParts& parts) {
  const Lattice& lattice = parts.state->lattice();
  SiteField<double>& size = add_adhesion_fields(*parts.fields, LatticeGeometry(lattice));
  const ElasticProblem& problem = parts.substrate->problem();
  const std::vector<double> diagonal =
      stiffness_diagonal(problem, unit_element_stiffness(problem.poisson_ratio));
  parts.adhesions = std::make_unique<FocalAdhesionModel>(adhesion_params_from(*s.adhesions()),
                                                         lattice, size, diagonal);
  parts.adhesion_listener = std::make_unique<AdhesionCopyListener>(*parts.adhesions);
  parts.hamiltonian.add_copy_listener(*parts.adhesion_listener);
}

void attach_adhesions(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  FocalAdhesionModel& model = simulation.set_adhesions(std::move(parts.adhesions));
  simulation.own(std::move(parts.adhesion_listener));
  RandomStream seeding(s.seed(), stream_number(StreamId::kAdhesion), ~std::uint64_t{0});
  model.initialise(simulation.state(), seeding);
  parts.add_phase(PhaseStage::kAfterSweep, std::make_unique<AdhesionReseedPhase>(model));
}

}  // namespace cellmatrix
