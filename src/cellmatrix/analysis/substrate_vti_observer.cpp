#include "cellmatrix/analysis/substrate_vti_observer.hpp"

#include <utility>
#include <vector>

#include "cellmatrix/io/vti_writer.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix {

SubstrateVtiObserver::SubstrateVtiObserver(std::filesystem::path directory, double spacing_um,
                                           const FieldRegistry& fields,
                                           const std::vector<double>& displacement,
                                           VtiEncoding encoding)
    : directory_(std::move(directory)),
      spacing_um_(spacing_um),
      strain_(fields.read<SymTensor2>("strain_tensor")),
      principal_(fields.read<Principal>("strain")),
      stress_(fields.read<SymTensor2>("stress")),
      hydrostatic_(fields.read<double>("hydrostatic_stress")),
      modulus_(fields.read<double>("youngs_modulus")),
      displacement_(displacement),
      encoding_(encoding) {
  std::filesystem::create_directories(directory_);
}

void SubstrateVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const int w = lattice.width(), h = lattice.height();
  const auto n = static_cast<std::size_t>(w) * h;
  std::vector<double> strain(3 * n), principal(2 * n), stress(3 * n), hydrostatic(n), modulus(n);
  // The nodal displacement as point data, 3 components (z = 0) for ParaView's glyphs and
  // "warp by vector", in µm.
  const auto nodes = static_cast<std::size_t>(w + 1) * (h + 1);
  std::vector<double> displacement(3 * nodes, 0.0);
  for (std::size_t k = 0; k < nodes; ++k) {
    displacement[3 * k] = displacement_[2 * k] * kMicrometresPerMetre;
    displacement[3 * k + 1] = displacement_[2 * k + 1] * kMicrometresPerMetre;
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t k = static_cast<std::size_t>(x + y * w);
      const SymTensor2& e = strain_.at(x, y);
      const SymTensor2& s = stress_.at(x, y);
      strain[3 * k] = e.xx, strain[3 * k + 1] = e.yy, strain[3 * k + 2] = e.xy;
      stress[3 * k] = s.xx, stress[3 * k + 1] = s.yy, stress[3 * k + 2] = s.xy;
      principal[2 * k] = principal_.at(x, y).first;
      principal[2 * k + 1] = principal_.at(x, y).second;
      hydrostatic[k] = hydrostatic_.at(x, y);
      modulus[k] = modulus_.at(x, y);
    }
  }
  write_vti_frame(directory_, observation.mcs, w, h, spacing_um_,
                  {VtiField{"strain_xx_yy_xy", std::span<const double>(strain), 3},
                   VtiField{"principal_strain", std::span<const double>(principal), 2},
                   VtiField{"stress_pa", std::span<const double>(stress), 3},
                   VtiField{"hydrostatic_stress_pa", std::span<const double>(hydrostatic)},
                   VtiField{"youngs_modulus_pa", std::span<const double>(modulus)},
                   VtiField{"displacement_um", std::span<const double>(displacement), 3, true}},
                  encoding_);
}

}  // namespace cellmatrix
