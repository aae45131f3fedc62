// cells.csv: one row per cell per sampled MCS (shape from the inertia tensor, thesis §2.4.4).
#pragma once

#include <filesystem>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/io/csv_writer.hpp"

namespace cellmatrix {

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

}  // namespace cellmatrix
