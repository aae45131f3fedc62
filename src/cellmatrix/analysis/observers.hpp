// The standard observers of a run folder:
//   CellTableObserver  cells.csv: one row per cell per sampled MCS (shape from the inertia
//                      tensor, thesis §2.4.4)
//   FrameObserver      frames/mcs_NNNNNN.png: cells coloured by kind, boundaries, scale bar
//   LatticeVtiObserver lattice/mcs_NNNNNN.vti: cell id and kind per site (ParaView)
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/io/frame_renderer.hpp"

namespace cellmatrix {

inline constexpr const char* kCellTableHeader =
    "mcs,cell,kind,area_px,perimeter_px,centroid_x_px,centroid_y_px,length_px,eccentricity,"
    "orientation_deg";

class CellTableObserver final : public Observer {
 public:
  explicit CellTableObserver(const std::filesystem::path& path);
  std::string_view name() const override { return "cells_csv"; }
  void observe(const Observation& observation) override;
  void finish() override;

 private:
  CsvWriter writer_;
};

class FrameObserver final : public Observer {
 public:
  FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um);
  std::string_view name() const override { return "frames"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  FrameStyle style_;
  double spacing_um_;
};

class LatticeVtiObserver final : public Observer {
 public:
  LatticeVtiObserver(std::filesystem::path directory, double spacing_um);
  std::string_view name() const override { return "lattice_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
};

// "mcs_000120.png" style names (6 digits, more when needed).
std::string mcs_file_name(std::int64_t mcs, const std::string& extension);

}  // namespace cellmatrix
