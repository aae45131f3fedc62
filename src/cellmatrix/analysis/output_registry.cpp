#include "cellmatrix/analysis/output_registry.hpp"

#include <algorithm>
#include <utility>

#include "cellmatrix/analysis/observers.hpp"
#include "cellmatrix/core/validate.hpp"

namespace cellmatrix {
namespace {

ParamSpec every_spec(std::string doc) {
  return make_param("every", ParamType::kInteger, "MCS", 1.0, std::nullopt, "", std::move(doc));
}

ParamSpec flag(std::string key, std::string def, std::string doc) {
  return make_param(std::move(key), ParamType::kBoolean, "", std::nullopt, std::nullopt,
                    std::move(def), std::move(doc));
}

// How the VTI outputs encode their arrays (io/vti_writer.hpp).
ParamSpec vti_encoding_spec() {
  return make_param("vti_encoding", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"zlib\"",
                    "VTI arrays: zlib (compressed binary, ParaView's own), base64 (uncompressed "
                    "binary) or ascii (readable)",
                    {"zlib", "base64", "ascii"});
}

void no_check(const ParamValues&, const OutputSources&) {}

// The part an output reads must exist: an error at the table's `type` key otherwise.
void require(bool present, const ParamValues& v, const std::string& type, const std::string& what) {
  if (!present) {
    throw v.error("type", "'" + v.path() + ".type': output '" + type + "' needs " + what +
                              " in the scenario");
  }
}

OutputFactory cells_output() {
  return {{"cells",
           "cells.csv: per cell and sampled MCS the id, kind, area, perimeter, centroid, "
           "length, eccentricity, orientation, time",
           {every_spec("sampling interval (MCS 0 and the last MCS always)")}},
          no_check,
          [](const ParamValues&, const OutputSources& s, const std::filesystem::path& out) {
            return std::make_unique<CellTableObserver>(out / "cells.csv", s.seconds_per_mcs);
          }};
}

OutputFactory adhesions_output() {
  return {{"adhesions",
           "adhesions.csv: focal-adhesion counts and sizes per cell (ch. 4)",
           {every_spec("sampling interval")}},
          [](const ParamValues& v, const OutputSources& s) {
            require(s.adhesions != nullptr, v, "adhesions", "[adhesions]");
          },
          [](const ParamValues&, const OutputSources& s, const std::filesystem::path& out) {
            return std::make_unique<AdhesionTableObserver>(out / "adhesions.csv", *s.adhesions);
          }};
}

// Every name of `metrics` a measure, none twice.
void check_metrics(const ParamValues& v, const OutputSources&) {
  const std::vector<std::string> known = metric_names();
  const std::vector<std::string> asked = v.texts("metrics");
  const std::string key = v.path() + ".metrics";
  for (std::size_t i = 0; i < asked.size(); ++i) {
    const std::string& name = asked[i];
    if (std::find(asked.begin(), asked.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        asked.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw v.error("metrics", "measure '" + name + "' is listed twice in '" + key + "'");
    }
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string message = "unknown measure '" + name + "' in '" + key + "'";
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    message += did_you_mean(name, known, " (measures: " + list + ")");
    throw v.error("metrics", message);
  }
}

OutputFactory metrics_output() {
  return {{"metrics",
           "metrics.csv: the tissue measures of `metrics` per sampled MCS",
           {every_spec("sampling interval"),
            make_param("metrics", ParamType::kStringArray, "", std::nullopt, std::nullopt, "[]",
                       "measures in metrics.csv (cellmatrix_morphometry scalar measures, e.g. "
                       "\"compactness\", and \"H_cum\"); [] = all (mean_adhesion_size only with "
                       "[adhesions])"),
            make_param("order_radius", ParamType::kReal, "µm", 0.0, std::nullopt, "0",
                       "radius r of the order_parameter S(r) in metrics.csv and analyze (§3.5: "
                       "100 µm local, 0 = the global S over the whole lattice)")}},
          check_metrics,
          [](const ParamValues& v, const OutputSources& s, const std::filesystem::path& out) {
            return std::make_unique<MetricsObserver>(out / "metrics.csv", metrics_settings(v, s),
                                                     s.fields, s.sweep_totals);
          }};
}

std::vector<ParamSpec> frame_specs() {
  return {
      every_spec("PNG frame interval"),
      make_param("pixels_per_site", ParamType::kInteger, "pixels", 1.0, 32.0, "3",
                 "frame magnification"),
      make_param("scale_bar_um", ParamType::kReal, "µm", 0.0, std::nullopt, "0",
                 "scale bar length in frames (0 = a round length about 1/5 of the width)"),
      flag("strain_lines", "true",
           "draw principal-strain line pieces in frames (with a substrate)"),
      make_param("strain_line_every", ParamType::kInteger, "sites", 1.0, 100.0, "3",
                 "spacing of the strain line pieces and traction arrows"),
      make_param("frame_background", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"none\"",
                 "colour map of a substrate field under the cells in frames: strain and stress "
                 "from 0, E from its lowest value, to the frame's largest (a uniform E is blue)",
                 {"none", "principal_strain", "hydrostatic_stress", "youngs_modulus"}),
      flag("traction_arrows", "false", "draw the nodal traction forces as arrows in frames"),
      flag("legend", "true",
           "a strip below each frame: MCS and time, the kinds, the colour map with its range "
           "and unit, the strain lines' scale"),
      make_param("frame_field", ParamType::kString, "", std::nullopt, std::nullopt, "\"\"",
                 "chemical field ([fields.NAME]) drawn under the cells in frames, cells "
                 "semi-transparent on top (\"\" = none; not with frame_background)"),
      make_param("field_colour_map", ParamType::kChoice, "", std::nullopt, std::nullopt, "\"grey\"",
                 "frame_field map: grey (white = 0 → black = max, as fig. 6.2) or colour "
                 "(viridis-like, purple → yellow)",
                 {"grey", "colour"}),
      make_param("field_scale_max", ParamType::kReal, "concentration", 0.0, std::nullopt, "0",
                 "concentration at the top of the frame_field map (0 = each frame's maximum; a "
                 "fixed value makes the frames of a movie comparable)")};
}

void check_frames(const ParamValues& v, const OutputSources& s) {
  const std::string field = v.text("frame_field");
  if (field.empty()) return;
  const auto& names = s.chemical_fields;
  if (std::find(names.begin(), names.end(), field) == names.end()) {
    std::string message =
        "unknown chemical field '" + field + "' in '" + v.path() + ".frame_field'";
    if (names.empty()) {
      message += " (the scenario has no [fields.NAME] table)";
    } else {
      message += did_you_mean(field, names);
    }
    throw v.error("frame_field", message);
  }
  if (v.text("frame_background") != "none") {
    throw v.error("frame_field", "'" + v.path() + ".frame_field' and '" + v.path() +
                                     ".frame_background' are both set: a frame has one map "
                                     "under the cells");
  }
}

// The substrate's layers of a frame (strain lines, background map, adhesions, arrows).
StrainOverlay substrate_overlay(const ParamValues& v, const OutputSources& s) {
  StrainOverlay overlay;
  if (s.substrate == nullptr) return overlay;
  FieldRegistry& fields = *s.fields;
  overlay.every = static_cast<int>(v.integer("strain_line_every"));
  if (v.boolean("strain_lines")) overlay.strain = &fields.read<Principal>("strain");
  const std::string background = v.text("frame_background");
  if (background == "principal_strain") {
    overlay.background = FrameBackground::kPrincipalStrain;
    overlay.background_strain = &fields.read<Principal>("strain");
  } else if (background == "hydrostatic_stress") {
    overlay.background = FrameBackground::kHydrostaticStress;
    overlay.background_scalar = &fields.read<double>("hydrostatic_stress");
  } else if (background == "youngs_modulus") {
    overlay.background = FrameBackground::kYoungsModulus;
    overlay.background_scalar = &fields.read<double>("youngs_modulus");
  }
  if (s.adhesions != nullptr) {
    overlay.adhesion_size = &fields.read<double>("adhesion_size");
    overlay.adhesion_max = s.adhesions->params().max_size;
  }
  if (v.boolean("traction_arrows")) overlay.nodal_force = s.nodal_force;
  return overlay;
}

OutputFactory frames_output() {
  return {{"frames", "frames/mcs_NNNNNN.png: the cells, with the substrate's or a field's layers",
           frame_specs()},
          check_frames,
          [](const ParamValues& v, const OutputSources& s, const std::filesystem::path& out) {
            FrameStyle style;
            style.pixels_per_site = static_cast<int>(v.integer("pixels_per_site"));
            style.scale_bar_um = v.real("scale_bar_um");
            FieldMap field_map;
            if (const std::string name = v.text("frame_field"); !name.empty()) {
              field_map.field = &s.fields->read<double>(name);
              field_map.colour_map = v.text("field_colour_map") == "colour"
                                         ? FieldColourMap::kColour
                                         : FieldColourMap::kGrey;
              field_map.scale_max = v.real("field_scale_max");
              field_map.name = name;
              const auto& names = s.chemical_fields;
              const auto at = std::find(names.begin(), names.end(), name) - names.begin();
              if (static_cast<std::size_t>(at) < s.chemical_field_units.size()) {
                field_map.unit = s.chemical_field_units[static_cast<std::size_t>(at)];
              }
            }
            const FrameLegend legend{v.boolean("legend"), s.seconds_per_mcs};
            return std::make_unique<FrameObserver>(out / "frames", style, s.spacing_um,
                                                   substrate_overlay(v, s), field_map, legend);
          }};
}

OutputFactory lattice_vti_output() {
  return {{"lattice_vti",
           "lattice/mcs_NNNNNN.vti: cell id and kind per site (and FA sizes)",
           {every_spec("VTK lattice interval"), vti_encoding_spec()}},
          no_check,
          [](const ParamValues& v, const OutputSources& s, const std::filesystem::path& out) {
            const SiteField<double>* adhesion_size =
                s.adhesions != nullptr ? &s.fields->read<double>("adhesion_size") : nullptr;
            return std::make_unique<LatticeVtiObserver>(out / "lattice", s.spacing_um,
                                                        adhesion_size,
                                                        vti_encoding_from(v.text("vti_encoding")));
          }};
}

OutputFactory substrate_vti_output() {
  return {{"substrate_vti",
           "substrate/mcs_NNNNNN.vti: strain, stress, principal strain, E, displacement",
           {every_spec("VTK substrate fields interval"), vti_encoding_spec()}},
          [](const ParamValues& v, const OutputSources& s) {
            require(s.substrate != nullptr, v, "substrate_vti", "[substrate]");
          },
          [](const ParamValues& v, const OutputSources& s, const std::filesystem::path& out) {
            return std::make_unique<SubstrateVtiObserver>(
                out / "substrate", s.spacing_um, *s.fields, s.substrate->displacement(),
                vti_encoding_from(v.text("vti_encoding")));
          }};
}

OutputFactory field_vti_output() {
  return {{"field_vti",
           "fields/mcs_NNNNNN.vti: every [fields.NAME] and cell_id per site",
           {every_spec("VTK chemical fields interval"), vti_encoding_spec()}},
          [](const ParamValues& v, const OutputSources& s) {
            require(!s.chemical_fields.empty(), v, "field_vti", "a [fields.NAME] table");
            const auto& names = s.chemical_fields;
            if (std::find(names.begin(), names.end(), "cell_id") != names.end()) {
              throw v.error("type", "'" + v.path() +
                                        ".type': a field named 'cell_id' clashes with the cell "
                                        "id array of fields/*.vti");
            }
          },
          [](const ParamValues& v, const OutputSources& s, const std::filesystem::path& out) {
            std::vector<NamedField> fields;
            for (const std::string& name : s.chemical_fields) {
              fields.push_back({name, &s.fields->read<double>(name)});
            }
            return std::make_unique<FieldVtiObserver>(out / "fields", s.spacing_um,
                                                      std::move(fields),
                                                      vti_encoding_from(v.text("vti_encoding")));
          }};
}

}  // namespace

MetricsSettings metrics_settings(const ParamValues& values, const OutputSources& sources) {
  MetricsSettings settings;
  settings.measures = values.texts("metrics");
  if (settings.measures.empty()) settings.measures = default_metrics(sources.adhesions != nullptr);
  settings.seconds_per_mcs = sources.seconds_per_mcs;
  settings.closing_angle_deg = sources.closing_angle_deg;
  settings.order_radius = values.real("order_radius") / sources.spacing_um;
  return settings;
}

const std::vector<OutputFactory>& output_registry() {
  static const std::vector<OutputFactory> registry = {
      cells_output(),       adhesions_output(),     metrics_output(),   frames_output(),
      lattice_vti_output(), substrate_vti_output(), field_vti_output(),
  };
  return registry;
}

const OutputFactory* find_output(std::string_view type) {
  for (const OutputFactory& f : output_registry()) {
    if (f.spec.type == type) return &f;
  }
  return nullptr;
}

std::vector<ParamSpec> output_options(std::string_view type) {
  std::vector<ParamSpec> options;
  if (const OutputFactory* f = find_output(type)) {
    for (const ParamSpec& p : f->spec.params) {
      if (p.key != "every" && p.key != "type") options.push_back(p);
    }
  }
  return options;
}

}  // namespace cellmatrix
