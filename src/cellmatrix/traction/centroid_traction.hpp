// Centroid-pull traction (van Oers et al. 2014, thesis ch. 2; fig. 3.7A and §3.5 of ch. 3):
// every node of a cell pulls towards the cell's centre, in proportion to its distance from it.
//
//   F_i = μ_t · n_c · (X_c − x_i),   μ_t = μ / t
//
// n_c the number of the cell's nodes (traction_model.hpp), x_i in metres, μ the tension per
// unit length (N/m), t the substrate thickness (m); N per metre of thickness.
//
// Reading of the thesis. Ch. 2 (the van Oers et al. 2014 paper) writes the model as the
// all-pairs sum F_i = μ·Σ_j (x_j − x_i) (eq. 2.7) and states that "the resultant forces point
// towards the cell centroid, and are proportional to the distance from it"; ch. 3 calls the
// same model "forces pointed towards the center of mass" (fig. 3.7A, §3.5). The identity
// Σ_j (x_j − x_i) = n_c·(x̄_c − x_i), x̄_c the mean of the cell's nodes, makes the two
// statements agree exactly when the centre is the node mean; that is the default
// (center = kNodeMean), identical to FmaTraction with line_of_sight = false, balanced exactly.
// center = kSiteCentroid uses the cell's centre of mass instead (the mean of its site centres,
// eq. 2.11, i.e. the area centroid of its squares); it differs from the node mean by a
// fraction of a site for irregular shapes, and the forces then leave a net resultant
// μ_t·n_c²·(X_c − x̄_c) (zero for shapes symmetric about their centre).
#pragma once

#include <memory>
#include <span>
#include <string_view>

#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

namespace traction_detail {
struct Scratch;
}  // namespace traction_detail

enum class CentroidKind {
  kNodeMean,      // mean of the cell's nodes (eq. 2.7 exactly)
  kSiteCentroid,  // centre of mass of the cell's sites (eq. 2.11 + ½ site)
};

struct CentroidParams {
  double traction = 1e-5;      // μ, N/m
  double thickness_m = 10e-6;  // t, m
  double spacing_m = 2.5e-6;   // Δx, m
  CentroidKind center = CentroidKind::kNodeMean;
};

class CentroidTraction final : public TractionModel {
 public:
  explicit CentroidTraction(CentroidParams params);
  ~CentroidTraction() override;
  std::string_view name() const override { return "centroid"; }
  // Not safe to call concurrently on one object (it reuses scratch buffers).
  void compute(const CpmState& state, std::span<Vec2> nodal_force) const override;
  const CentroidParams& params() const { return params_; }

 private:
  CentroidParams params_;
  std::unique_ptr<traction_detail::Scratch> scratch_;
};

}  // namespace cellmatrix
