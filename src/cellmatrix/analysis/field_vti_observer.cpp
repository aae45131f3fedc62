#include "cellmatrix/analysis/field_vti_observer.hpp"

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {

FieldVtiObserver::FieldVtiObserver(std::filesystem::path directory, double spacing_um,
                                   std::vector<NamedField> fields, VtiEncoding encoding)
    : directory_(std::move(directory)),
      spacing_um_(spacing_um),
      fields_(std::move(fields)),
      encoding_(encoding) {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const NamedField& f = fields_[i];
    if (f.field == nullptr || f.name.empty() || f.name == "cell_id") {
      throw std::invalid_argument("field_vti: bad field '" + f.name + "'");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (fields_[j].name == f.name) {
        throw std::invalid_argument("field_vti: field '" + f.name + "' given twice");
      }
    }
  }
  std::filesystem::create_directories(directory_);
}

void FieldVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  std::vector<std::vector<double>> values;
  values.reserve(fields_.size());
  std::vector<VtiField> arrays = {VtiField{"cell_id", std::span<const std::uint32_t>(cells)}};
  for (const NamedField& f : fields_) {
    values.push_back(f.field->snapshot());
    arrays.push_back(VtiField{f.name, std::span<const double>(values.back())});
  }
  write_vti_frame(directory_, observation.mcs, lattice.width(), lattice.height(), spacing_um_,
                  arrays, encoding_);
}

}  // namespace cellmatrix
