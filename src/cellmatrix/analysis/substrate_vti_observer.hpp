// substrate/mcs_NNNNNN.vti: the substrate's strain, stress, E and displacement per element.
#pragma once

#include <filesystem>
#include <vector>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

// substrate/mcs_NNNNNN.vti: per site (= element) strain tensor, principal strains, stress
// tensor, hydrostatic stress, Young's modulus, and the displacement averaged over the
// element's four corner nodes (µm).
class SubstrateVtiObserver final : public Observer {
 public:
  SubstrateVtiObserver(std::filesystem::path directory, double spacing_um,
                       const FieldRegistry& fields, const std::vector<double>& displacement,
                       VtiEncoding encoding = VtiEncoding::kZlib);
  std::string_view name() const override { return "substrate_vti"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  std::filesystem::path directory_;
  double spacing_um_;
  // Taken with FieldRegistry::read at construction: the substrate then computes stresses.
  const SiteField<SymTensor2>& strain_;
  const SiteField<Principal>& principal_;
  const SiteField<SymTensor2>& stress_;
  const SiteField<double>& hydrostatic_;
  const SiteField<double>& modulus_;
  const std::vector<double>& displacement_;
  VtiEncoding encoding_;
};

}  // namespace cellmatrix
