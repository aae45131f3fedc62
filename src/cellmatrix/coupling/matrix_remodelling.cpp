#include "cellmatrix/coupling/matrix_remodelling.hpp"

#include <algorithm>
#include <cmath>

namespace cellmatrix {
namespace {

// The mass carried across a face from `from` to `to` by the face's mean normal displacement
// `normal_u` (positive: from → to), limited to a quarter of the upwind element.
double face_transfer(double normal_u, double rate, double spacing, double from, double to) {
  const double fraction = std::min(0.25, rate * std::abs(normal_u) / spacing);
  return normal_u >= 0.0 ? fraction * from : -fraction * to;
}

}  // namespace

DensitySplit density_split(const SiteField<double>& density, const Lattice& lattice) {
  double cells = 0.0, medium = 0.0;
  std::int64_t cell_sites = 0, medium_sites = 0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const bool cell = lattice.at(x, y) != kMediumCell;
      (cell ? cells : medium) += density.at(x, y);
      ++(cell ? cell_sites : medium_sites);
    }
  }
  const auto mean_of = [](double sum, std::int64_t sites) {
    return sites > 0 ? sum / static_cast<double>(sites) : 0.0;
  };
  return {mean_of(cells, cell_sites), mean_of(medium, medium_sites),
          mean_of(cells + medium, cell_sites + medium_sites)};
}

MatrixRemodellingPhase::MatrixRemodellingPhase(RemodellingParams params, Substrate& substrate,
                                               SiteField<double>& density,
                                               SiteField<double>& youngs_modulus)
    : params_(params), substrate_(substrate), density_(density), modulus_(youngs_modulus) {
  const LatticeGeometry& g = modulus_.geometry();
  initial_modulus_.reserve(static_cast<std::size_t>(g.width) * g.height);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) initial_modulus_.push_back(modulus_.at(x, y));
  }
  change_.assign(initial_modulus_.size(), 0.0);
}

void MatrixRemodellingPhase::apply(SimulationContext& context) {
  const StructuredMesh& mesh = substrate_.problem().mesh;
  const std::vector<double>& u = substrate_.displacement();
  const double h = mesh.spacing_m;
  const auto ux = [&](int i, int j) { return u[2 * static_cast<std::size_t>(mesh.node(i, j))]; };
  const auto uy = [&](int i, int j) {
    return u[2 * static_cast<std::size_t>(mesh.node(i, j)) + 1];
  };
  std::fill(change_.begin(), change_.end(), 0.0);
  const auto element = [&](int i, int j) {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * mesh.nx;
  };
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      if (i + 1 < mesh.nx) {  // the face x = i + 1 between elements (i, j) and (i + 1, j)
        const double normal_u = 0.5 * (ux(i + 1, j) + ux(i + 1, j + 1));
        const double moved =
            face_transfer(normal_u, params_.rate, h, density_.at(i, j), density_.at(i + 1, j));
        change_[element(i, j)] -= moved;
        change_[element(i + 1, j)] += moved;
      }
      if (j + 1 < mesh.ny) {  // the face y = j + 1 between elements (i, j) and (i, j + 1)
        const double normal_u = 0.5 * (uy(i, j + 1) + uy(i + 1, j + 1));
        const double moved =
            face_transfer(normal_u, params_.rate, h, density_.at(i, j), density_.at(i, j + 1));
        change_[element(i, j)] -= moved;
        change_[element(i, j + 1)] += moved;
      }
    }
  }
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) density_.at(i, j) += change_[element(i, j)];
  }
  if ((context.mcs + 1) % params_.every != 0) return;
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      modulus_.at(i, j) =
          initial_modulus_[element(i, j)] *
          std::pow(std::max(density_.at(i, j), params_.density_min), params_.exponent);
    }
  }
  substrate_.moduli_changed();
}

}  // namespace cellmatrix
