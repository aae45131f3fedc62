#include "cellmatrix/analysis/lattice_vti_observer.hpp"

#include <cstdint>
#include <utility>
#include <vector>

#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {

LatticeVtiObserver::LatticeVtiObserver(std::filesystem::path directory, double spacing_um,
                                       const SiteField<double>* adhesion_size, VtiEncoding encoding)
    : directory_(std::move(directory)),
      spacing_um_(spacing_um),
      adhesion_size_(adhesion_size),
      encoding_(encoding) {
  std::filesystem::create_directories(directory_);
}

void LatticeVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  std::vector<std::uint32_t> kinds(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    kinds[i] = observation.state.cells().kind(cells[i]);
  std::vector<VtiField> fields = {VtiField{"cell_id", std::span<const std::uint32_t>(cells)},
                                  VtiField{"kind", std::span<const std::uint32_t>(kinds)}};
  std::vector<double> adhesion;
  if (adhesion_size_ != nullptr) {
    adhesion = adhesion_size_->snapshot();
    fields.push_back(VtiField{"adhesion_size", std::span<const double>(adhesion)});
  }
  write_vti_frame(directory_, observation.mcs, lattice.width(), lattice.height(), spacing_um_,
                  fields, encoding_);
}

}  // namespace cellmatrix
