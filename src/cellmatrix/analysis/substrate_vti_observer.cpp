#include "cellmatrix/analysis/substrate_vti_observer.hpp"

#include <utility>
#include <vector>

#include "cellmatrix/io/vti_writer.hpp"
#include "cellmatrix/lattice/lattice.hpp"

namespace cellmatrix {

SubstrateVtiObserver::SubstrateVtiObserver(std::filesystem::path directory, double spacing_um,
                                           const FieldRegistry& fields,
                                           const std::vector<double>& displacement)
    : directory_(std::move(directory)),
      spacing_um_(spacing_um),
      strain_(fields.read<SymTensor2>("strain_tensor")),
      principal_(fields.read<Principal>("strain")),
      stress_(fields.read<SymTensor2>("stress")),
      hydrostatic_(fields.read<double>("hydrostatic_stress")),
      modulus_(fields.read<double>("youngs_modulus")),
      displacement_(displacement) {
  std::filesystem::create_directories(directory_);
}

void SubstrateVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const int w = lattice.width(), h = lattice.height();
  const auto n = static_cast<std::size_t>(w) * h;
  std::vector<double> strain(3 * n), principal(2 * n), stress(3 * n), hydrostatic(n), modulus(n),
      displacement(2 * n);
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
      // Mean of the four corner nodes (i + j·(w+1)), in µm.
      for (int c = 0; c < 2; ++c) {
        double sum = 0;
        for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
          sum += displacement_[2 * static_cast<std::size_t>((x + di) + (y + dj) * (w + 1)) + c];
        }
        displacement[2 * k + c] = 0.25 * sum * kMicrometresPerMetre;
      }
    }
  }
  write_vti_atomically(directory_ / mcs_file_name(observation.mcs, "vti"), w, h, spacing_um_,
                       {VtiField{"strain_xx_yy_xy", std::span<const double>(strain), 3},
                        VtiField{"principal_strain", std::span<const double>(principal), 2},
                        VtiField{"stress_pa", std::span<const double>(stress), 3},
                        VtiField{"hydrostatic_stress_pa", std::span<const double>(hydrostatic)},
                        VtiField{"youngs_modulus_pa", std::span<const double>(modulus)},
                        VtiField{"displacement_um", std::span<const double>(displacement), 2}},
                       VtiEncoding::kBase64);
}

}  // namespace cellmatrix
