// The substrate's linear elasticity problem on a structured mesh aligned with the lattice
// (thesis §2.4.2, §3.4.2, eq. 2.3–2.6).
//
// One bilinear four-node square element per lattice site: element (i, j) ↔ site (i, j), with
// corner nodes (i, j), (i+1, j), (i+1, j+1), (i, j+1) counter-clockwise; node (i, j) has index
// i + j·(nx+1) and DOFs 2·node (x) and 2·node + 1 (y). Plane stress, isotropic, linear:
//
//   D = E/(1 − ν²) [[1, ν, 0], [ν, 1, 0], [0, 0, (1 − ν)/2]]            (eq. 2.6)
//   K_e = ∫ Bᵀ D B dΩ  (2×2 Gauss, exact for the square element)         (eq. 2.4)
//
// Per unit thickness, as the original code (model-spec §3): K_e of a square element does not
// depend on its size, loads are forces per unit thickness (N/m), displacements in m when E is
// in Pa. Young's modulus may differ per element; fixed DOFs have u = 0.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/core/tensor.hpp"

namespace cellmatrix {

struct StructuredMesh {
  int nx = 0;                 // elements along x (= lattice width)
  int ny = 0;                 // elements along y
  double spacing_m = 2.5e-6;  // element edge Δx in metres
  int nodes_x() const { return nx + 1; }
  int node_count() const { return (nx + 1) * (ny + 1); }
  int node(int i, int j) const { return i + j * (nx + 1); }
  int dof_count() const { return 2 * node_count(); }
  int element_count() const { return nx * ny; }
  // Global DOFs of element (i, j) in local order u0x, u0y, u1x, u1y, u2x, u2y, u3x, u3y.
  std::array<int, 8> element_dofs(int i, int j) const {
    const int n0 = node(i, j), n1 = node(i + 1, j), n2 = node(i + 1, j + 1), n3 = node(i, j + 1);
    return {2 * n0, 2 * n0 + 1, 2 * n1, 2 * n1 + 1, 2 * n2, 2 * n2 + 1, 2 * n3, 2 * n3 + 1};
  }
};

// Young's modulus per element (Pa), read in place. A substrate's moduli view its
// `youngs_modulus` SiteField, the one storage of E (Substrate re-points them there), so that
// the assembly, the solvers and the terms that read E all see the same values; a problem built
// without a lattice (tests, benchmarks) owns its values instead. Copies of an owning
// ElementModuli own a copy; copies of a view view the same field.
class ElementModuli {
 public:
  ElementModuli() = default;
  // Owned: nx × ny elements of modulus `value`.
  ElementModuli(int nx, int ny, double value);
  // A view of nx × ny values, element (i, j) at origin[i + j·stride], that outlive it.
  static ElementModuli view(const double* origin, std::ptrdiff_t stride, int nx, int ny);
  ElementModuli(const ElementModuli& other);
  ElementModuli& operator=(const ElementModuli& other);
  ElementModuli(ElementModuli&& other) noexcept;
  ElementModuli& operator=(ElementModuli&& other) noexcept;

  double operator()(int i, int j) const { return origin_[i + j * stride_]; }
  // Row j: elements i = 0 … nx − 1, contiguous.
  const double* row(int j) const { return origin_ + j * stride_; }
  // Owned values only (std::logic_error for a view).
  void set(int i, int j, double value);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  bool owns_values() const { return !owned_.empty(); }

 private:
  void point_at_owned();
  std::vector<double> owned_;
  const double* origin_ = nullptr;
  std::ptrdiff_t stride_ = 0;
  int nx_ = 0, ny_ = 0;
};

struct ElasticProblem {
  StructuredMesh mesh;
  ElementModuli youngs_modulus;  // Pa, per element (i, j)
  double poisson_ratio = 0.45;
  std::vector<std::uint8_t> fixed;  // per DOF: 1 = displacement fixed at 0
};

using ElementMatrix = std::array<double, 64>;  // row-major 8 × 8

// K_e for E = 1 Pa (scale by the element's E), per unit thickness.
ElementMatrix unit_element_stiffness(double poisson_ratio);

// y = Σ_e K_e u over all DOFs, element by element, with `times(i, j, local, out)` writing
// out = K_e·local for element (i, j) (local: its 8 displacements in element DOF order, fixed
// DOFs read as 0); rows and columns of fixed DOFs act as the identity, so that K restricted to
// the free DOFs is what is solved. The one assembly loop of the linear K and the hyperelastic
// tangent.
template <typename ElementTimes>
void apply_element_matrices(const ElasticProblem& problem, std::span<const double> u,
                            std::span<double> y, ElementTimes times) {
  const StructuredMesh& mesh = problem.mesh;
  std::fill(y.begin(), y.end(), 0.0);
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      const auto dofs = mesh.element_dofs(i, j);
      double local[8], out[8];
      for (int a = 0; a < 8; ++a) local[a] = problem.fixed[dofs[a]] ? 0.0 : u[dofs[a]];
      times(i, j, local, out);
      for (int r = 0; r < 8; ++r) y[dofs[r]] += out[r];
    }
  }
  for (std::size_t d = 0; d < y.size(); ++d) {
    if (problem.fixed[d]) y[d] = u[d];
  }
}

// y = K u over all DOFs (matrix-free, element by element; apply_element_matrices).
void apply_stiffness(const ElasticProblem& problem, const ElementMatrix& unit_stiffness,
                     std::span<const double> u, std::span<double> y);

// Diagonal of K (fixed DOFs: 1).
std::vector<double> stiffness_diagonal(const ElasticProblem& problem,
                                       const ElementMatrix& unit_stiffness);

// Compressed sparse rows of K over all DOFs, fixed rows/columns replaced by the identity.
struct CsrMatrix {
  int rows = 0;
  std::vector<int> row_start;  // rows + 1
  std::vector<int> column;
  std::vector<double> value;
};
CsrMatrix assemble_stiffness(const ElasticProblem& problem);

// Strain at the centre of element (i, j) from its corner displacements (eq. 3.3–3.5),
// tensor shear (ε_xy = γ_xy/2).
SymTensor2 element_strain(const StructuredMesh& mesh, std::span<const double> u, int i, int j);

// The same strain from the interleaved (x, y) displacements of the element's lower corners
// (lower[0..3]: corners 0 and 1) and upper corners (upper[0..3]: corners 3 and 2), at
// scale = 1/(2h): the one formula, inline for the loops over element rows.
inline SymTensor2 corner_strain(const double* lower, const double* upper, double scale) {
  const double u0x = lower[0], u0y = lower[1], u1x = lower[2], u1y = lower[3];
  const double u3x = upper[0], u3y = upper[1], u2x = upper[2], u2y = upper[3];
  // At the centre dN_a/dx = ξ_a/(2h), dN_a/dy = η_a/(2h), ξ = (−1, 1, 1, −1),
  // η = (−1, −1, 1, 1): Σ ξ_a u_ax, Σ η_a u_ay, Σ (η_a u_ax + ξ_a u_ay), summed from 0.0 in
  // corner order (0.0 + −0.0 is +0.0: the sign of a zero is part of the result).
  const double exx = (((0.0 + -u0x) + u1x) + u2x) - u3x;
  const double eyy = (((0.0 + -u0y) - u1y) + u2y) + u3y;
  const double gxy = (((0.0 + (-u0x + -u0y)) + (-u1x + u1y)) + (u2x + u2y)) + (u3x + -u3y);
  return {exx * scale, eyy * scale, 0.5 * gxy * scale};
}
// How far displacement `u` is from `reference` in element strain: the largest difference of a
// strain component (xx, yy, xy) over all elements, and the largest strain component of
// `reference` (the solver accuracy bar of issue 16: difference ≤ 1e-3 · max strain).
struct StrainDifference {
  double max_difference = 0.0;
  double max_strain = 0.0;
  double relative() const { return max_strain > 0.0 ? max_difference / max_strain : 0.0; }
};
StrainDifference strain_difference(const StructuredMesh& mesh, std::span<const double> reference,
                                   std::span<const double> u);
// Plane-stress stress σ = D ε (Pa) for Young's modulus E.
SymTensor2 plane_stress(const SymTensor2& strain, double youngs_modulus, double poisson_ratio);

// Every border node fixed (the thesis's boundary condition).
std::vector<std::uint8_t> fixed_border(const StructuredMesh& mesh);

}  // namespace cellmatrix
