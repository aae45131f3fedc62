#include "cellmatrix/scenario/fields_section.hpp"

#include <optional>

#include "cellmatrix/cpm/terms/kind_params.hpp"

namespace cellmatrix {

const ObjectSpec& field_spec() {
  static const ObjectSpec s{
      "fields",
      "a chemical field: ∂c/∂t = D∇²c + α·1[σ>0] − ε·c·1[region] (eq. 6.4/6.10)",
      // At most 1e-3 m²/s: far above any molecule's in water or air (≈1e-9, ≈1e-5).
      {make_param("diffusion", ParamType::kReal, "m²/s", 0.0, 1e-3, "1.5e-12",
                  "D (table 6.1: 1.5e-12 m²/s)"),
       make_param("secretion", ParamType::kRealPerKind, "concentration/s", 0.0, std::nullopt, "0",
                  "α, secretion by cells of each kind (table 6.1: 5e-4)"),
       make_param("decay", ParamType::kReal, "1/s", 0.0, std::nullopt, "0",
                  "ε, first-order decay (table 6.1: 5e-3)"),
       make_param("decay_region", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"medium\"",
                  "where the field decays (ch. 6: the medium)", {"medium", "cells", "everywhere"}),
       make_param("boundary", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"sink\"",
                  "at walls: sink (c = 0 beyond the lattice, ch. 6) or no flux",
                  {"sink", "no_flux"}),
       make_param("scheme", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"explicit\"",
                  "forward Euler (ch. 6) or backward Euler solved by CG", {"explicit", "implicit"}),
       make_param("on_unstable", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"error\"",
                  "an explicit step beyond the stability limit: refuse, or split into sub-steps",
                  {"error", "substep"}),
       make_param("time_step", ParamType::kReal, "s", 1e-12, std::nullopt, "0.2",
                  "dt of one field step (table 6.1: 0.2 s)"),
       make_param("steps_per_mcs", ParamType::kInteger, "1", 0.0, std::nullopt, "15",
                  "field steps per MCS (table 6.1: 15)"),
       make_param("start_mcs", ParamType::kInteger, "MCS", 0.0, std::nullopt, "0",
                  "the field runs from this MCS on (ch. 6: 100)"),
       make_param("latent", ParamType::kReal, "concentration", 0.0, std::nullopt, "0",
                  "a latent pool L bound to the matrix on every site at t = 0, released by the "
                  "substrate's hydrostatic stress into the field (ch. 7, TGF-β; needs "
                  "[substrate])"),
       make_param("release_rate", ParamType::kReal, "1/s", 0.0, std::nullopt, "0",
                  "k_r: dL/dt = −k_r σ_h/(σ_h + σ_r) L, the release rate at high stress"),
       make_param("release_stress", ParamType::kReal, "Pa", 1e-9, std::nullopt, "1000",
                  "σ_r: the hydrostatic stress of half the release rate"),
       make_param("unit", ParamType::kString, "", std::nullopt, std::nullopt, "\"a.u.\"",
                  "the unit of c, shown in frame legends (ch. 6 concentrations are "
                  "dimensionless: arbitrary units)")}};
  return s;
}

namespace {

// The latent pool NAME_latent (a field, so frames, VTI output and checkpoints carry it) and its
// release by the substrate's hydrostatic stress.
std::unique_ptr<StressRelease> stress_release_of(const std::string& name, const ParamValues& v,
                                                 FieldRegistry& fields) {
  if (!fields.has("hydrostatic_stress")) {
    throw v.error("latent",
                  "'" + v.path() + ".latent' is released by matrix stress and needs a [substrate]");
  }
  const std::string pool = name + "_latent";
  if (fields.has(pool)) throw v.error("latent", "a field named '" + pool + "' exists already");
  const LatticeGeometry geometry = fields.get<double>(name).geometry();
  SiteField<double>& latent = fields.add<double>(pool, geometry, 0.0);
  for (int y = 0; y < geometry.height; ++y) {
    for (int x = 0; x < geometry.width; ++x) latent.at(x, y) = v.real("latent");
  }
  return std::make_unique<StressRelease>(
      StressReleaseParams{v.real("release_rate"), v.real("release_stress")}, latent,
      fields.read<double>("hydrostatic_stress"));
}

}  // namespace

std::unique_ptr<FieldPhase> build_field(const std::string& name, const ParamValues& v,
                                        const CpmState& state, FieldRegistry& fields) {
  if (fields.has(name)) throw v.error("diffusion", "a field named '" + name + "' exists already");
  SiteField<double>& field = fields.add<double>(name, LatticeGeometry(state.lattice()), 0.0);
  ReactionDiffusionParams p;
  p.diffusion = v.real("diffusion");
  p.spacing = state.lattice().spacing_m();
  CellSourceParams cell_params;
  cell_params.secretion = per_kind_values(v, "secretion", state.cells());
  cell_params.decay = v.real("decay");
  const std::string region = v.text("decay_region");
  cell_params.decay_region = region == "cells"        ? DecayRegion::kCells
                             : region == "everywhere" ? DecayRegion::kEverywhere
                                                      : DecayRegion::kMedium;
  p.walls = v.text("boundary") == "no_flux" ? WallBoundary::kNoFlux : WallBoundary::kSink;
  p.scheme = v.text("scheme") == "implicit" ? TimeScheme::kImplicit : TimeScheme::kExplicit;
  p.on_unstable =
      v.text("on_unstable") == "substep" ? UnstablePolicy::kSubstep : UnstablePolicy::kError;
  std::unique_ptr<ReactionDiffusion> rd;
  std::optional<CellSources> sources;
  try {
    sources.emplace(std::move(cell_params));
    p.max_rate = sources->max_rate();
    rd = std::make_unique<ReactionDiffusion>(p, state.lattice(), field);
    // Refuse an unstable explicit step at load time, naming the key (substeps_for also
    // refuses one that would need more than ReactionDiffusion::kMaxSubsteps sub-steps).
    if (p.scheme == TimeScheme::kExplicit && rd->substeps_for(v.real("time_step")) > 1 &&
        p.on_unstable == UnstablePolicy::kError) {
      throw v.error("time_step", "'" + v.path() +
                                     ".time_step' = " + std::to_string(v.real("time_step")) +
                                     " s is beyond the explicit stability limit " +
                                     std::to_string(rd->stable_dt()) +
                                     " s (set on_unstable = \"substep\" or scheme = \"implicit\")");
    }
  } catch (const std::invalid_argument& e) {
    throw v.error("diffusion", e.what());
  }
  auto phase = std::make_unique<FieldPhase>(
      name, std::move(rd), std::move(*sources), v.real("time_step"),
      static_cast<int>(v.integer("steps_per_mcs")), v.integer("start_mcs"));
  if (v.real("latent") > 0.0 && v.real("release_rate") > 0.0) {
    phase->set_stress_release(stress_release_of(name, v, fields));
  }
  return phase;
}

namespace {

// output.field_vti_every writes a cell_id array beside the fields; a field of that name would
// clash with it (an [[outputs]] field_vti table has the same check in the output registry,
// reported at its own `type` key).
void check_field_vti_names(const Scenario& s) {
  if (s.output().integer("field_vti_every") <= 0) return;
  for (const NamedObject& f : s.fields()) {
    if (f.name == "cell_id") {
      throw s.output().error("field_vti_every",
                             "'output.field_vti_every': a field named 'cell_id' clashes with "
                             "the cell id array of fields/*.vti");
    }
  }
}

}  // namespace

void add_fields(const Scenario& s, SimulationParts& parts) {
  for (const NamedObject& f : s.fields()) {
    parts.add_phase(PhaseStage::kChemistry,
                    build_field(f.name, f.values, *parts.state, *parts.fields));
  }
  check_field_vti_names(s);
}

}  // namespace cellmatrix
