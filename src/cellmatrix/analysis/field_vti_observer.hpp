// fields/mcs_NNNNNN.vti: every chemical field and the cell id per site.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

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
                   std::vector<NamedField> fields, VtiEncoding encoding = VtiEncoding::kZlib);
  std::string_view name() const override { return "field_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  std::vector<NamedField> fields_;
  VtiEncoding encoding_;
};

}  // namespace cellmatrix
