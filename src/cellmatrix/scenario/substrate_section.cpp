#include "cellmatrix/scenario/substrate_section.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cellmatrix/coupling/matrix_remodelling.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/io/csv_grid.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"

namespace cellmatrix {
namespace {

std::vector<double> read_modulus_csv(const ParamValues& v, const std::string& dir, int width,
                                     int height) {
  std::filesystem::path path = v.text("modulus_file");
  if (path.is_relative()) path = std::filesystem::path(dir) / path;
  if (!std::filesystem::exists(path)) {
    throw v.error("modulus_file", "cannot open '" + path.string() + "'");
  }
  const CsvGrid grid = read_csv_grid(path, [](double e) {
    return e > 0 ? std::string() : std::string("Young's modulus must be > 0 Pa");
  });
  if (grid.width != width || grid.height != height) {
    throw v.error("modulus_file", "'" + path.string() + "' is " + std::to_string(grid.width) + "×" +
                                      std::to_string(grid.height) + ", the lattice is " +
                                      std::to_string(width) + "×" + std::to_string(height));
  }
  return grid.values;
}

// "direct: …; multigrid: …; …" from the registry.
std::string solver_doc() {
  std::string doc = "linear solver of K u = f:";
  for (const SolverEntry& s : solver_registry()) doc += " " + s.name + " (" + s.doc + ");";
  doc.back() = '.';
  return doc;
}

}  // namespace

void check_solver_keys(const toml::table& table, const ParamValues& values) {
  const SolverEntry* solver = find_solver(values.text("solver"));
  for (const std::string& key : keys_unread_by(*solver)) {
    if (!table.contains(key)) continue;
    std::string readers;
    for (const SolverEntry& s : solver_registry()) {
      if (s.reads(key)) readers += (readers.empty() ? "" : ", ") + s.name;
    }
    throw values.error(key, "'substrate." + key + "' is not read by solver '" + solver->name +
                                "' (only by " + readers + ")");
  }
}

namespace {

// The stretch_* keys written in a [substrate] table, in table order.
std::vector<std::string> stretch_keys(const toml::table& table) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : table) {
    if (key.str().starts_with("stretch_")) keys.emplace_back(key.str());
  }
  return keys;
}

// The keys a material reads beyond the linear substrate's, by material.
std::vector<std::string> material_keys(const std::string& material) {
  if (material == "linear") return {};
  std::vector<std::string> keys{"newton_tolerance", "newton_max_iterations"};
  if (material == "power_stiffening") keys.emplace_back("material_stiffening_strain");
  if (material == "exponential_stiffening") keys.emplace_back("material_stiffening_exponent");
  return keys;
}

std::vector<std::string> keys_unread_by_material(const std::string& material) {
  const std::vector<std::string> read = material_keys(material);
  std::vector<std::string> unread;
  for (const char* key : {"material_stiffening_strain", "material_stiffening_exponent",
                          "newton_tolerance", "newton_max_iterations"}) {
    if (std::find(read.begin(), read.end(), key) == read.end()) unread.emplace_back(key);
  }
  return unread;
}

}  // namespace

void check_material_keys(const toml::table& table, const ParamValues& values) {
  const std::string material = values.text("material");
  for (const std::string& key : keys_unread_by_material(material)) {
    if (table.contains(key)) {
      throw values.error(key,
                         "'substrate." + key + "' is not read by material = \"" + material + "\"");
    }
  }
  if (material == "linear") return;
  const auto refuse = [&](const char* key, const std::string& why) {
    throw values.error(
        key, "'substrate." + std::string(key) + "' with material = \"" + material + "\": " + why);
  };
  if (values.text("rheology") != "elastic") {
    refuse("rheology", "a hyperelastic substrate with memory is not built");
  }
  if (values.real("remodelling_rate") > 0.0) {
    refuse("remodelling_rate", "remodelling a hyperelastic substrate is not built");
  }
  if (values.text("stress_modulus") == "uniform") {
    refuse("stress_modulus", "the stresses are the material's own (Cauchy) stresses");
  }
}

HyperelasticParams hyperelastic_params(const ParamValues& v) {
  const std::string material = v.text("material");
  HyperelasticParams params;
  for (const StiffeningLaw law :
       {StiffeningLaw::kNeoHookean, StiffeningLaw::kPower, StiffeningLaw::kExponential}) {
    if (stiffening_law_name(law) == material) params.law = law;  // the spec's choice names
  }
  params.stiffening_strain = v.real("material_stiffening_strain");
  params.stiffening_exponent = v.real("material_stiffening_exponent");
  params.tolerance = v.real("newton_tolerance");
  params.max_iterations = static_cast<int>(v.integer("newton_max_iterations"));
  return params;
}

void check_stretch_keys(const toml::table& table, const ParamValues& values) {
  if (values.text("boundary") == "stretch") return;
  if (const std::vector<std::string> keys = stretch_keys(table); !keys.empty()) {
    throw values.error(keys.front(),
                       "'substrate." + keys.front() +
                           "' needs boundary = \"stretch\" (a fixed border carries no stretch)");
  }
}

toml::table resolved_substrate(const ParamValues& values) {
  toml::table table = values.table();
  for (const std::string& key : keys_unread_by(*find_solver(values.text("solver")))) {
    table.erase(key);
  }
  if (values.text("boundary") != "stretch") {
    for (const std::string& key : stretch_keys(table)) table.erase(key);
  }
  for (const std::string& key : keys_unread_by_material(values.text("material"))) {
    table.erase(key);
  }
  return table;
}

const ObjectSpec& substrate_spec() {
  static const ObjectSpec s{
      "substrate",
      "plane-stress substrate, one bilinear element per site (eq. 2.3–2.6): linear elastic, or "
      "hyperelastic with `material`",
      // Up to 1e13 Pa: glass (fig. 4.3's 1e11) with room; 1e308 overflowed the assembly.
      {make_param("youngs_modulus", ParamType::kReal, "Pa", 1e-3, 1e13, "10000",
                  "Young's modulus E (ch. 2: 0.5–32 kPa); E₀ of a gradient"),
       make_param("poisson_ratio", ParamType::kReal, "1", 0.0, 0.4999, "0.45", "Poisson's ratio ν"),
       make_param("modulus", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"uniform\"",
                  "E per element: uniform, a linear gradient along x (§4.4.5), or from a file",
                  {"uniform", "gradient", "file"}),
       make_param("gradient_slope", ParamType::kReal, "Pa/µm", std::nullopt, std::nullopt, "20",
                  "slope of E(x) = max(1 Pa, E₀ + slope·(x − x₀)) (ch. 4: 20 Pa/µm)"),
       make_param("gradient_origin", ParamType::kReal, "µm", std::nullopt, std::nullopt, "250",
                  "x₀ where E = E₀ (ch. 4: pixel 100 = 250 µm)"),
       make_param("modulus_file", ParamType::kString, "", std::nullopt, std::nullopt, "\"\"",
                  "CSV of E in Pa per site, first line = top row (modulus = \"file\")"),
       make_param("stress_modulus", ParamType::kChoice, "", std::nullopt, std::nullopt,
                  "\"element\"",
                  "stresses with each element's own E, or with youngs_modulus everywhere (the "
                  "original's behaviour on gradients, model-spec §3)",
                  {"element", "uniform"}),
       make_param("boundary", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"fixed\"",
                  "fixed border (u = 0) or uniaxial stretch with free sides (ch. 3)",
                  {"fixed", "stretch"}),
       make_param("stretch_stress", ParamType::kReal, "Pa", 0.0, std::nullopt, "0",
                  "uniaxial boundary stress σ of the stretch"),
       make_param("stretch_angle_deg", ParamType::kReal, "degrees", 0.0, 180.0, "0",
                  "stretch direction θ ∈ [0, 180): stress along (−sin θ, cos θ); 0° = along y"),
       make_param("stretch_biaxial_ratio", ParamType::kReal, "1", -1.0, 1.0, "0",
                  "σ⊥/σ∥: the stress across the stretch direction as a fraction of the stress "
                  "along it (0 uniaxial, 1 equibiaxial, < 0 compression across)"),
       make_param("stretch_cyclic_stress", ParamType::kReal, "Pa", 0.0, std::nullopt, "0",
                  "cyclic stretch: s(t) = stretch_stress + this · w(t/P), w ∈ [0, 1] starting "
                  "at 0; 0 = a static stretch"),
       make_param("stretch_waveform", ParamType::kChoice, "", std::nullopt, std::nullopt,
                  "\"sine\"",
                  "w of a cyclic stretch: sine (1 − cos 2πφ)/2, triangle 1 − |1 − 2φ|, or square "
                  "(0 then 1 in each cycle)",
                  {"sine", "triangle", "square"}),
       make_param("stretch_period_mcs", ParamType::kReal, "MCS", 2.0, std::nullopt, "10",
                  "period P of a cyclic stretch, ≥ 2: the stretch is sampled once per MCS, at its "
                  "start (seconds = P · simulation.seconds_per_mcs, or adhesions.fa_time)"),
       make_param("rheology", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"elastic\"",
                  "elastic (undeformed again every MCS, the thesis), kelvin_voigt (σ = Eε + ηε̇) "
                  "or zener (E in parallel with a Maxwell arm κE, τ): a substrate with memory, "
                  "one implicit-Euler step of simulation.seconds_per_mcs per MCS",
                  {"elastic", "kelvin_voigt", "zener"}),
       make_param("relaxation_time", ParamType::kReal, "s", 0.0, 1e12, "0",
                  "τ of the viscoelastic rheology (Kelvin–Voigt: η/E; Zener: the Maxwell arm's)"),
       make_param("maxwell_modulus_ratio", ParamType::kReal, "1", 0.0, 1e6, "1",
                  "κ = E₁/E of the Zener Maxwell arm (instantaneous modulus (1 + κ)E)"),
       make_param("material", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"linear\"",
                  "constitutive law: linear (eq. 2.6, the thesis), or a hyperelastic matrix "
                  "solved by Newton iterations: neo_hookean, power_stiffening (distortional "
                  "secant modulus μ(1 + |ε|/ε_st), eq. 2.9 made real) or exponential_stiffening "
                  "(Demiray); substrate/hyperelastic.hpp",
                  {"linear", "neo_hookean", "power_stiffening", "exponential_stiffening"}),
       make_param("material_stiffening_strain", ParamType::kReal, "1", 1e-4, 10.0, "0.1",
                  "ε_st of power_stiffening (eq. 2.9's stiffening strain)"),
       make_param("material_stiffening_exponent", ParamType::kReal, "1", 0.0, 1000.0, "5",
                  "b of exponential_stiffening, W = μ/(2b)(e^{bĪ} − 1)"),
       // 1e-3, as the linear multigrid default: two Newton steps per MCS on the stiffening
       // network, element strains within 3.3e-4 of the largest strain of a solve to 1e-11
       // (`make bench`), under the 1e-3 bar of issue 16.
       make_param("newton_tolerance", ParamType::kReal, "1", 1e-14, 1e-2, "1e-3",
                  "hyperelastic: Newton stops at ‖f − f_int(u)‖ ≤ this · ‖f‖"),
       make_param("newton_max_iterations", ParamType::kInteger, "1", 1.0, 1000.0, "30",
                  "hyperelastic: Newton iterations per solve"),
       make_param("remodelling_rate", ParamType::kReal, "1/MCS", 0.0, 1.0, "0",
                  "r: the fraction of each MCS's displacement that becomes a permanent flow of "
                  "the matrix density ρ (continuity equation; E = E₀ρ^m; 0: off; "
                  "coupling/matrix_remodelling.hpp)"),
       make_param("remodelling_exponent", ParamType::kReal, "1", 0.0, 10.0, "2",
                  "m of E = E₀ρ^m (collagen gels: 2–3)"),
       make_param("remodelling_every", ParamType::kInteger, "MCS", 1.0, std::nullopt, "10",
                  "MCS between stiffness updates (each sets the solver up again)"),
       make_param("density_min", ParamType::kReal, "1", 1e-6, 1.0, "0.1",
                  "floor of ρ in E = E₀ρ^m (thinned matrix keeps E ≥ E₀ρ_min^m)"),
       // Multigrid at 1e-3 is the fastest at the accuracy bar of issue 16 (element strains
       // within 1e-3 of the largest strain of the exact solution; it gives ≈ 1e-4 on the
       // coupled network, `make bench` prints it) and has no factorisation stall.
       make_param("solver", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"multigrid\"",
                  solver_doc(), solver_names()),
       make_param("tolerance", ParamType::kReal, "1", 0.0, 1.0, "0",
                  "multigrid: relative residual ‖f − Ku‖/‖f‖; jacobi_pcg: ψ of rᵀD⁻¹r ≤ "
                  "ψ·fᵀD⁻¹f; 0 = the solver's own: 1e-3 for multigrid (strain error ≈ 1e-4 of "
                  "the largest strain), 1e-5 for jacobi_pcg (the original's ψ)"),
       make_param("max_iterations", ParamType::kInteger, "1", 1.0, std::nullopt, "10000",
                  "iteration limit of the iterative solvers")}};
  return s;
}

StretchProtocol stretch_protocol(const ParamValues& v) {
  const std::string waveform = v.text("stretch_waveform");
  return {v.real("stretch_stress"),
          v.real("stretch_cyclic_stress"),
          waveform == "triangle" ? StretchWaveform::kTriangle
          : waveform == "square" ? StretchWaveform::kSquare
                                 : StretchWaveform::kSine,
          v.real("stretch_period_mcs"),
          v.real("stretch_biaxial_ratio"),
          v.real("stretch_angle_deg")};
}

std::vector<double> boundary_load_from(const ParamValues& v, const StructuredMesh& mesh) {
  std::vector<double> load(static_cast<std::size_t>(mesh.dof_count()), 0.0);
  if (v.text("boundary") == "stretch") add_stretch_loads(mesh, stretch_protocol(v), 0.0, load);
  return load;
}

std::unique_ptr<Substrate> build_substrate(const ParamValues& v, const Lattice& lattice,
                                           const std::string& scenario_dir, FieldRegistry& fields) {
  ElasticProblem problem;
  problem.mesh = {lattice.width(), lattice.height(), lattice.spacing_m()};
  problem.poisson_ratio = v.real("poisson_ratio");
  // E is written once, into the youngs_modulus field, which the problem and the solvers view.
  SubstrateFields substrate_fields = add_substrate_fields(fields, LatticeGeometry(lattice));
  SiteField<double>& e = *substrate_fields.youngs_modulus;
  const double e0 = v.real("youngs_modulus");
  const std::string modulus = v.text("modulus");
  if (modulus == "file") {
    const std::vector<double> from_file =
        read_modulus_csv(v, scenario_dir, lattice.width(), lattice.height());
    for (int j = 0; j < lattice.height(); ++j) {
      for (int i = 0; i < lattice.width(); ++i) {
        e.at(i, j) = from_file[static_cast<std::size_t>(i + j * lattice.width())];
      }
    }
  } else {
    const double slope = modulus == "gradient" ? v.real("gradient_slope") : 0.0;
    const double origin = v.real("gradient_origin");
    for (int j = 0; j < lattice.height(); ++j) {
      for (int i = 0; i < lattice.width(); ++i) {
        const double x_um = i * lattice.spacing_um();
        e.at(i, j) = modulus == "gradient" ? std::max(1.0, e0 + slope * (x_um - origin)) : e0;
      }
    }
  }
  problem.youngs_modulus = moduli_view(e);
  std::vector<double> boundary_load = boundary_load_from(v, problem.mesh);
  problem.fixed = v.text("boundary") == "stretch" ? pinned_rigid_modes(problem.mesh)
                                                  : fixed_border(problem.mesh);
  const SolverEntry& entry = *find_solver(v.text("solver"));
  const double tolerance = v.real("tolerance");
  const IterativeSolverParams iterative{tolerance > 0.0 ? tolerance : entry.default_tolerance,
                                        static_cast<int>(v.integer("max_iterations"))};
  std::unique_ptr<LinearSolver> solver = entry.make(iterative);
  auto substrate = std::make_unique<Substrate>(std::move(problem), std::move(solver),
                                               substrate_fields, std::move(boundary_load));
  if (v.text("stress_modulus") == "uniform") substrate->set_uniform_stress_modulus(e0);
  if (v.text("material") != "linear") substrate->set_hyperelasticity(hyperelastic_params(v));
  return substrate;
}

ViscoelasticParams viscoelastic_params(const Scenario& s) {
  const ParamValues& v = *s.substrate();
  const std::string rheology = v.text("rheology");
  ViscoelasticParams params;
  params.rheology = rheology == "kelvin_voigt" ? Rheology::kKelvinVoigt
                    : rheology == "zener"      ? Rheology::kZener
                                               : Rheology::kElastic;
  params.relaxation_time_s = v.real("relaxation_time");
  params.maxwell_modulus_ratio = v.real("maxwell_modulus_ratio");
  params.time_step_s = seconds_per_mcs(s);
  if (params.rheology != Rheology::kElastic && !(params.time_step_s > 0.0)) {
    throw v.error("rheology", "'substrate.rheology' = \"" + rheology +
                                  "\" needs the time of one MCS: set simulation.seconds_per_mcs");
  }
  return params;
}

void add_substrate(const Scenario& s, SimulationParts& parts) {
  const bool periodic_x = s.lattice().text("boundary_x") == "periodic";
  if (periodic_x || s.lattice().text("boundary_y") == "periodic") {
    throw s.lattice().error(periodic_x ? "boundary_x" : "boundary_y",
                            "a substrate needs walls: the FEM mesh is not periodic");
  }
  parts.substrate =
      build_substrate(*s.substrate(), parts.state->lattice(), s.directory, *parts.fields);
  parts.substrate->set_viscoelasticity(viscoelastic_params(s));
  if (s.substrate()->real("remodelling_rate") > 0.0) {
    if (parts.substrate->viscoelasticity() != nullptr) {
      throw s.substrate()->error("remodelling_rate",
                                 "'substrate.remodelling_rate' with a viscoelastic rheology: the "
                                 "history K·uⁿ would belong to the old stiffness (not built)");
    }
    parts.fields->add<double>("matrix_density", LatticeGeometry(parts.state->lattice()), 1.0);
  }
}

void attach_substrate(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  Substrate& substrate = simulation.set_substrate(std::move(parts.substrate));
  const ParamValues& v = *s.substrate();
  const bool remodelled = v.real("remodelling_rate") > 0.0;
  if (remodelled) {
    FieldRegistry& fields = simulation.fields();
    const RemodellingParams params{v.real("remodelling_rate"), v.real("remodelling_exponent"),
                                   static_cast<int>(v.integer("remodelling_every")),
                                   v.real("density_min")};
    parts.add_phase(PhaseStage::kAfterSweep,
                    std::make_unique<MatrixRemodellingPhase>(params, substrate,
                                                             fields.get<double>("matrix_density"),
                                                             fields.get<double>("youngs_modulus")));
  }
  const StretchProtocol stretch = stretch_protocol(v);
  const bool cyclic = v.text("boundary") == "stretch" && stretch.time_dependent();
  if (cyclic || substrate.viscoelasticity() != nullptr || remodelled) {
    // A cyclic stretch sets the load first in each MCS (the substrate's wire runs before the
    // traction's, so this phase leads the mechanics stage). Without traction the substrate is
    // solved here every MCS: the load changes, a substrate with memory creeps under it, or a
    // remodelled one changes its stiffness.
    if (cyclic) {
      parts.add_phase(PhaseStage::kMechanics,
                      std::make_unique<BoundaryStretchPhase>(stretch, substrate));
    }
    if (!s.traction()) {
      parts.add_phase(PhaseStage::kMechanics, std::make_unique<SubstrateSolvePhase>(substrate));
      parts.add_phase(PhaseStage::kMechanics, std::make_unique<StrainPhase>(substrate));
    }
    return;
  }
  if (!s.traction()) {
    // The boundary load alone (a static stretch): solved once, when the run starts. A run
    // resumed from a checkpoint has the solved displacement already (and re-solving it warm
    // could change its last bits), so only its fields are derived again.
    simulation.add_before_first_run([&substrate] {
      if (substrate.solves() == 0) substrate.solve();
      substrate.update_fields();
    });
  }
}

}  // namespace cellmatrix
