// The standard observers of a run folder:
//   CellTableObserver  cells.csv: one row per cell per sampled MCS (shape from the inertia
//                      tensor, thesis §2.4.4)
//   FrameObserver      frames/mcs_NNNNNN.png: cells coloured by kind, boundaries, scale bar
//   LatticeVtiObserver lattice/mcs_NNNNNN.vti: cell id and kind per site (ParaView)
//   FieldVtiObserver   fields/mcs_NNNNNN.vti: every chemical field and the cell id per site
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/io/frame_renderer.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

// Checkpoint state of a CSV table written by an observer (CsvWriter::committed_bytes, rows).
void save_table_state(const CsvWriter& writer, CheckpointWriter& out);
void load_table_state(CsvWriter& writer, CheckpointReader& in);

inline constexpr const char* kCellTableHeader =
    "mcs,cell,kind,area_px,perimeter_px,centroid_x_px,centroid_y_px,length_px,eccentricity,"
    "orientation_deg,time_s";

class CellTableObserver final : public Observer {
 public:
  // seconds_per_mcs > 0: time_s = MCS·seconds_per_mcs; 0: the time_s column is left empty.
  explicit CellTableObserver(const std::filesystem::path& path, double seconds_per_mcs = 0.0);
  std::string_view name() const override { return "cells_csv"; }
  void observe(const Observation& observation) override;
  void finish() override;
  // Checkpoints: the table's committed size and row count; a resumed run cuts the .partial
  // back to them and appends.
  void save_state(CheckpointWriter& out) const override { save_table_state(writer_, out); }
  void load_state(CheckpointReader& in) override { load_table_state(writer_, in); }

 private:
  CsvWriter writer_;
  double seconds_per_mcs_;
};

// Optional substrate overlays of frames (thesis figures):
//  * principal-strain line pieces: on every `every`-th site, a segment along the first
//    principal direction with length ∝ |ε₁| (the largest |ε₁| of the frame spans `every`
//    sites), black for stretch, red for compression;
//  * a colour map under the cells (medium sites): |ε₁|, the hydrostatic stress or E, scaled
//    from 0 to the frame's maximum (white → blue → dark red);
//  * traction arrows: on every `every`-th node, the nodal force, the largest spanning `every`
//    sites, blue.
enum class FrameBackground { kNone, kPrincipalStrain, kHydrostaticStress, kYoungsModulus };

struct StrainOverlay {
  const SiteField<Principal>* strain = nullptr;  // line pieces (nullptr: none)
  int every = 3;
  FrameBackground background = FrameBackground::kNone;
  const SiteField<Principal>* background_strain = nullptr;
  const SiteField<double>* background_scalar = nullptr;  // stress or modulus
  const std::vector<Vec2>* nodal_force = nullptr;        // traction arrows (nullptr: none)
  // Focal-adhesion size per cell site, drawn as a dot coloured by N/N_max (nullptr: none).
  const SiteField<double>* adhesion_size = nullptr;
  double adhesion_max = 1.0;
};

// A chemical field drawn under the cells of frames (thesis fig. 6.2A: the inhibitor with the
// tissue on top): every site takes the map's colour of c / scale_max, cells are blended over
// it semi-transparently with their boundaries on top (FrameStyle::cell_opacity), and a colour
// bar at the top right gives the scale.
struct FieldMap {
  const SiteField<double>* field = nullptr;  // nullptr: none
  FieldColourMap colour_map = FieldColourMap::kGrey;
  // Concentration at the dark (grey) or yellow (colour) end. 0: the frame's own maximum; a
  // fixed value makes the frames of a movie comparable.
  double scale_max = 0;
};

class FrameObserver final : public Observer {
 public:
  // A field map and a substrate background (overlay.background) are exclusive: one map under
  // the cells (std::invalid_argument otherwise).
  FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um,
                StrainOverlay overlay = {}, FieldMap field_map = {});
  std::string_view name() const override { return "frames"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  void draw_strain(RgbImage& image, const Lattice& lattice) const;
  std::vector<Rgb> background_colours(const Lattice& lattice) const;
  void draw_traction(RgbImage& image, const Lattice& lattice) const;
  void draw_adhesions(RgbImage& image, const Lattice& lattice) const;

  std::filesystem::path directory_;
  FrameStyle style_;
  double spacing_um_;
  StrainOverlay overlay_;
  FieldMap field_map_;
};

class LatticeVtiObserver final : public Observer {
 public:
  // adhesion_size (optional): also written, as "adhesion_size" (focal-adhesion N per site).
  LatticeVtiObserver(std::filesystem::path directory, double spacing_um,
                     const SiteField<double>* adhesion_size = nullptr);
  std::string_view name() const override { return "lattice_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  const SiteField<double>* adhesion_size_;
};

// A chemical field as the VTI writer names it.
struct NamedField {
  std::string name;
  const SiteField<double>* field = nullptr;
};

// fields/mcs_NNNNNN.vti: per site the cell id ("cell_id", so ParaView can draw the cells over
// a field) and every given field under its own name (Float64, base64).
class FieldVtiObserver final : public Observer {
 public:
  // Throws std::invalid_argument for a null field or a name that is empty, repeated or
  // "cell_id".
  FieldVtiObserver(std::filesystem::path directory, double spacing_um,
                   std::vector<NamedField> fields);
  std::string_view name() const override { return "field_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  std::vector<NamedField> fields_;
};

// substrate/mcs_NNNNNN.vti: per site (= element) strain tensor, principal strains, stress
// tensor, hydrostatic stress, Young's modulus, and the displacement averaged over the
// element's four corner nodes (µm).
class SubstrateVtiObserver final : public Observer {
 public:
  SubstrateVtiObserver(std::filesystem::path directory, double spacing_um,
                       const FieldRegistry& fields, const std::vector<double>& displacement);
  std::string_view name() const override { return "substrate_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  const FieldRegistry& fields_;
  const std::vector<double>& displacement_;
};

// adhesions.csv: per cell per sampled MCS the focal-adhesion summary (thesis ch. 4): number of
// cell sites, sites with N > N₀, ΣN, the free pool N_a, and a histogram of N over 10 bins of
// width N_b/10 (the last bin also holds N ≥ N_b); time_s = MCS·t_FA.
class AdhesionTableObserver final : public Observer {
 public:
  AdhesionTableObserver(const std::filesystem::path& path, const FocalAdhesionModel& model);
  std::string_view name() const override { return "adhesions_csv"; }
  void observe(const Observation& observation) override;
  void finish() override;
  void save_state(CheckpointWriter& out) const override { save_table_state(writer_, out); }
  void load_state(CheckpointReader& in) override { load_table_state(writer_, in); }

 private:
  const FocalAdhesionModel& model_;
  CsvWriter writer_;
};

// "mcs_000120.png" style names (6 digits, more when needed).
std::string mcs_file_name(std::int64_t mcs, const std::string& extension);

}  // namespace cellmatrix
