// lattice/mcs_NNNNNN.vti: cell id and kind per site (and the FA size with adhesions), for
// ParaView.
#pragma once

#include <filesystem>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

class LatticeVtiObserver final : public Observer {
 public:
  // adhesion_size (optional): also written, as "adhesion_size" (focal-adhesion N per site).
  LatticeVtiObserver(std::filesystem::path directory, double spacing_um,
                     const SiteField<double>* adhesion_size = nullptr,
                     VtiEncoding encoding = VtiEncoding::kZlib);
  std::string_view name() const override { return "lattice_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  const SiteField<double>* adhesion_size_;
  VtiEncoding encoding_;
};

}  // namespace cellmatrix
