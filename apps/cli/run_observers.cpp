// Observers of a run folder, wired from the scenario's [output] section.
#include "run_observers.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "cellmatrix/analysis/observers.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"

namespace cellmatrix::cli {

MetricsSettings metrics_settings(const Scenario& s) {
  MetricsSettings settings;
  settings.measures = s.output.texts("metrics");
  if (settings.measures.empty()) settings.measures = default_metrics(s.adhesions.has_value());
  settings.seconds_per_mcs = seconds_per_mcs(s);
  // Aggregates are closed along the stretch axis (§3.5), 90° from the stretch angle.
  if (s.substrate)
    settings.closing_angle_deg = stretch_axis_deg(s.substrate->real("stretch_angle_deg"));
  settings.order_radius = s.output.real("order_radius") / s.lattice.real("spacing");
  return settings;
}

void add_observers(Simulation& simulation, const Scenario& s, const std::filesystem::path& out) {
  const double spacing = s.lattice.real("spacing");
  const Trigger cells_trigger{std::max<std::int64_t>(s.output.integer("cells_every"), 0)};
  simulation.add_observer(
      std::make_unique<CellTableObserver>(out / "cells.csv", seconds_per_mcs(s)), cells_trigger);
  if (const FocalAdhesionModel* adhesions = simulation.adhesions()) {
    simulation.add_observer(
        std::make_unique<AdhesionTableObserver>(out / "adhesions.csv", *adhesions), cells_trigger);
  }
  if (const auto every = s.output.integer("metrics_every"); every > 0) {
    // build_simulation has checked the names; H_cum reads the sweep's running totals.
    const CpmSweep* sweep = simulation.cpm_sweep();
    simulation.add_observer(std::make_unique<MetricsObserver>(
                                out / "metrics.csv", metrics_settings(s), &simulation.fields(),
                                sweep != nullptr ? &sweep->totals() : nullptr),
                            Trigger{every});
  }
  if (const auto every = s.output.integer("frame_every"); every > 0) {
    FrameStyle style;
    style.pixels_per_site = static_cast<int>(s.output.integer("pixels_per_site"));
    style.scale_bar_um = s.output.real("scale_bar_um");
    StrainOverlay overlay;
    if (simulation.substrate() != nullptr) {
      overlay.every = static_cast<int>(s.output.integer("strain_line_every"));
      if (s.output.boolean("strain_lines")) {
        overlay.strain = &simulation.fields().get<Principal>("strain");
      }
      const std::string background = s.output.text("frame_background");
      if (background == "principal_strain") {
        overlay.background = FrameBackground::kPrincipalStrain;
        overlay.background_strain = &simulation.fields().get<Principal>("strain");
      } else if (background == "hydrostatic_stress") {
        overlay.background = FrameBackground::kHydrostaticStress;
        overlay.background_scalar = &simulation.fields().get<double>("hydrostatic_stress");
        simulation.substrate()->set_stress_needed(true);
      } else if (background == "youngs_modulus") {
        overlay.background = FrameBackground::kYoungsModulus;
        overlay.background_scalar = &simulation.fields().get<double>("youngs_modulus");
      }
      if (const FocalAdhesionModel* adhesions = simulation.adhesions()) {
        overlay.adhesion_size = &simulation.fields().get<double>("adhesion_size");
        overlay.adhesion_max = adhesions->params().max_size;
      }
      if (s.output.boolean("traction_arrows")) {
        if (const auto* traction = simulation.phase<TractionPhase>()) {
          overlay.nodal_force = &traction->nodal_force();
        }
      }
    }
    // build_simulation has checked that frame_field names a chemical field and that no
    // substrate background is asked for as well.
    FieldMap field_map;
    if (const std::string name = s.output.text("frame_field"); !name.empty()) {
      field_map.field = &simulation.fields().get<double>(name);
      field_map.colour_map = s.output.text("field_colour_map") == "colour" ? FieldColourMap::kColour
                                                                           : FieldColourMap::kGrey;
      field_map.scale_max = s.output.real("field_scale_max");
    }
    simulation.add_observer(
        std::make_unique<FrameObserver>(out / "frames", style, spacing, overlay, field_map),
        Trigger{every});
  }
  if (const auto every = s.output.integer("field_vti_every"); every > 0 && !s.fields.empty()) {
    std::vector<NamedField> fields;
    for (const NamedObject& f : s.fields) {
      fields.push_back({f.name, &simulation.fields().get<double>(f.name)});
    }
    simulation.add_observer(
        std::make_unique<FieldVtiObserver>(out / "fields", spacing, std::move(fields)),
        Trigger{every});
  }
  if (const auto every = s.output.integer("substrate_vti_every");
      every > 0 && simulation.substrate() != nullptr) {
    simulation.substrate()->set_stress_needed(true);
    simulation.add_observer(
        std::make_unique<SubstrateVtiObserver>(out / "substrate", spacing, simulation.fields(),
                                               simulation.substrate()->displacement()),
        Trigger{every});
  }
  if (const auto every = s.output.integer("vti_every"); every > 0) {
    const SiteField<double>* adhesion_size =
        simulation.adhesions() ? &simulation.fields().get<double>("adhesion_size") : nullptr;
    simulation.add_observer(
        std::make_unique<LatticeVtiObserver>(out / "lattice", spacing, adhesion_size),
        Trigger{every});
  }
}

}  // namespace cellmatrix::cli
