#include "cellmatrix/analysis/observers.hpp"

#include <fmt/format.h>

#include <sstream>
#include <vector>

#include "cellmatrix/io/png_writer.hpp"
#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {
namespace {

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> columns;
  std::stringstream in(header);
  std::string column;
  while (std::getline(in, column, ',')) columns.push_back(column);
  return columns;
}

}  // namespace

std::string mcs_file_name(std::int64_t mcs, const std::string& extension) {
  return fmt::format("mcs_{:06d}.{}", mcs, extension);
}

CellTableObserver::CellTableObserver(const std::filesystem::path& path)
    : writer_(path, split_header(kCellTableHeader)) {}

void CellTableObserver::observe(const Observation& observation) {
  const CellRegistry& cells = observation.state.cells();
  for (CellId c = 1; c < cells.cell_count(); ++c) {
    const CellMoments& m = cells.moments(c);
    if (m.area == 0) continue;
    const CellShape s = cells.shape(c);
    writer_.row({observation.mcs, c, cells.kinds()[cells.kind(c)].name, m.area, m.perimeter,
                 s.centroid_x, s.centroid_y, s.length, s.eccentricity, s.orientation_deg});
  }
  writer_.flush();
}

void CellTableObserver::finish() {
  writer_.finalize();
}

FrameObserver::FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um)
    : directory_(std::move(directory)), style_(style), spacing_um_(spacing_um) {
  std::filesystem::create_directories(directory_);
}

void FrameObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  const CellRegistry& registry = observation.state.cells();
  FrameInput input{lattice.width(), lattice.height(),
                   cells,           {registry.kind_table(), registry.cell_count()},
                   spacing_um_,     observation.mcs};
  write_png_atomically(directory_ / mcs_file_name(observation.mcs, "png"),
                       render_frame(input, style_));
}

LatticeVtiObserver::LatticeVtiObserver(std::filesystem::path directory, double spacing_um)
    : directory_(std::move(directory)), spacing_um_(spacing_um) {
  std::filesystem::create_directories(directory_);
}

void LatticeVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  std::vector<std::uint32_t> kinds(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    kinds[i] = observation.state.cells().kind(cells[i]);
  write_vti_atomically(directory_ / mcs_file_name(observation.mcs, "vti"), lattice.width(),
                       lattice.height(), spacing_um_,
                       {VtiField{"cell_id", std::span<const std::uint32_t>(cells)},
                        VtiField{"kind", std::span<const std::uint32_t>(kinds)}},
                       VtiEncoding::kBase64);
}

}  // namespace cellmatrix
