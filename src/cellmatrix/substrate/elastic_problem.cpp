#include "cellmatrix/substrate/elastic_problem.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace cellmatrix {

ElementModuli::ElementModuli(int nx, int ny, double value)
    : owned_(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), value), nx_(nx), ny_(ny) {
  point_at_owned();
}

ElementModuli ElementModuli::view(const double* origin, std::ptrdiff_t stride, int nx, int ny) {
  ElementModuli moduli;
  moduli.origin_ = origin;
  moduli.stride_ = stride;
  moduli.nx_ = nx;
  moduli.ny_ = ny;
  return moduli;
}

void ElementModuli::point_at_owned() {
  if (owned_.empty()) return;
  origin_ = owned_.data();
  stride_ = nx_;
}

// The copies keep the source's storage rule: an owning copy points at its own values.
ElementModuli::ElementModuli(const ElementModuli& other) {
  *this = other;
}

ElementModuli::ElementModuli(ElementModuli&& other) noexcept {
  *this = std::move(other);
}

ElementModuli& ElementModuli::operator=(const ElementModuli& other) {
  if (this != &other) {
    owned_ = other.owned_;
    origin_ = other.origin_;
    stride_ = other.stride_;
    nx_ = other.nx_;
    ny_ = other.ny_;
    point_at_owned();
  }
  return *this;
}

ElementModuli& ElementModuli::operator=(ElementModuli&& other) noexcept {
  if (this == &other) return *this;
  owned_ = std::move(other.owned_);  // a moved vector keeps its buffer
  origin_ = other.origin_;
  stride_ = other.stride_;
  nx_ = other.nx_;
  ny_ = other.ny_;
  point_at_owned();
  other.owned_.clear();  // the moved-from object is empty, not a view of this one
  other.origin_ = nullptr;
  other.stride_ = 0;
  other.nx_ = other.ny_ = 0;
  return *this;
}

void ElementModuli::set(int i, int j, double value) {
  if (owned_.empty()) throw std::logic_error("ElementModuli::set on a view");
  owned_[static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * nx_] = value;
}

namespace {

constexpr std::array<double, 4> kXi = {-1, 1, 1, -1};  // natural coordinates of the corners
constexpr std::array<double, 4> kEta = {-1, -1, 1, 1};

}  // namespace

ElementMatrix unit_element_stiffness(double nu) {
  // Unit square (h = 1; K_e is size independent per unit thickness), E = 1.
  const double factor = 1.0 / (1.0 - nu * nu);
  const double d[3][3] = {
      {factor, factor * nu, 0}, {factor * nu, factor, 0}, {0, 0, factor * (1 - nu) / 2}};
  ElementMatrix k{};
  const double g = 1.0 / std::sqrt(3.0);
  for (double xi : {-g, g}) {
    for (double eta : {-g, g}) {
      double b[3][8] = {};
      for (int a = 0; a < 4; ++a) {
        // dN/dx = 2·dN/dξ for h = 1.
        const double dndx = 2.0 * 0.25 * kXi[a] * (1 + eta * kEta[a]);
        const double dndy = 2.0 * 0.25 * kEta[a] * (1 + xi * kXi[a]);
        b[0][2 * a] = dndx;
        b[1][2 * a + 1] = dndy;
        b[2][2 * a] = dndy;
        b[2][2 * a + 1] = dndx;
      }
      const double weight = 0.25;  // (h/2)² · Gauss weight 1
      for (int r = 0; r < 8; ++r) {
        for (int c = 0; c < 8; ++c) {
          double sum = 0;
          for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q) sum += b[p][r] * d[p][q] * b[q][c];
          k[r * 8 + c] += weight * sum;
        }
      }
    }
  }
  return k;
}

void apply_stiffness(const ElasticProblem& problem, const ElementMatrix& ke,
                     std::span<const double> u, std::span<double> y) {
  apply_element_matrices(problem, u, y, [&](int i, int j, const double* local, double* out) {
    const double e = problem.youngs_modulus(i, j);
    for (int r = 0; r < 8; ++r) {
      double sum = 0;
      for (int c = 0; c < 8; ++c) sum += ke[r * 8 + c] * local[c];
      out[r] = e * sum;
    }
  });
}

std::vector<double> stiffness_diagonal(const ElasticProblem& problem, const ElementMatrix& ke) {
  const StructuredMesh& mesh = problem.mesh;
  std::vector<double> diagonal(static_cast<std::size_t>(mesh.dof_count()), 0.0);
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      const auto dofs = mesh.element_dofs(i, j);
      const double e = problem.youngs_modulus(i, j);
      for (int a = 0; a < 8; ++a) diagonal[dofs[a]] += e * ke[a * 8 + a];
    }
  }
  for (std::size_t d = 0; d < diagonal.size(); ++d) {
    if (problem.fixed[d]) diagonal[d] = 1.0;
  }
  return diagonal;
}

CsrMatrix assemble_stiffness(const ElasticProblem& problem) {
  const StructuredMesh& mesh = problem.mesh;
  const ElementMatrix ke = unit_element_stiffness(problem.poisson_ratio);
  const int n = mesh.dof_count();
  // Each DOF couples to the DOFs of the (up to 9) nodes around its node: at most 18 columns.
  constexpr int kMaxColumns = 18;
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  std::vector<int> columns(static_cast<std::size_t>(n) * kMaxColumns);
  std::vector<double> values(static_cast<std::size_t>(n) * kMaxColumns, 0.0);
  auto add = [&](int r, int c, double v) {
    int* row = &columns[static_cast<std::size_t>(r) * kMaxColumns];
    for (int k = 0; k < count[r]; ++k) {
      if (row[k] == c) {
        values[static_cast<std::size_t>(r) * kMaxColumns + k] += v;
        return;
      }
    }
    row[count[r]] = c;
    values[static_cast<std::size_t>(r) * kMaxColumns + count[r]] = v;
    ++count[r];
  };
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      const auto dofs = mesh.element_dofs(i, j);
      const double e = problem.youngs_modulus(i, j);
      for (int r = 0; r < 8; ++r) {
        if (problem.fixed[dofs[r]]) continue;
        for (int c = 0; c < 8; ++c) {
          if (problem.fixed[dofs[c]]) continue;
          add(dofs[r], dofs[c], e * ke[r * 8 + c]);
        }
      }
    }
  }
  CsrMatrix m;
  m.rows = n;
  m.row_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int r = 0; r < n; ++r) {
    if (problem.fixed[r]) add(r, r, 1.0);
    m.row_start[r + 1] = m.row_start[r] + count[r];
  }
  m.column.reserve(static_cast<std::size_t>(m.row_start[n]));
  m.value.reserve(static_cast<std::size_t>(m.row_start[n]));
  for (int r = 0; r < n; ++r) {
    std::vector<std::pair<int, double>> row;
    for (int k = 0; k < count[r]; ++k) {
      row.emplace_back(columns[static_cast<std::size_t>(r) * kMaxColumns + k],
                       values[static_cast<std::size_t>(r) * kMaxColumns + k]);
    }
    std::sort(row.begin(), row.end());
    for (const auto& [c, v] : row) {
      m.column.push_back(c);
      m.value.push_back(v);
    }
  }
  return m;
}

SymTensor2 element_strain(const StructuredMesh& mesh, std::span<const double> u, int i, int j) {
  return corner_strain(u.data() + 2 * static_cast<std::size_t>(mesh.node(i, j)),
                       u.data() + 2 * static_cast<std::size_t>(mesh.node(i, j + 1)),
                       1.0 / (2.0 * mesh.spacing_m));
}

StrainDifference strain_difference(const StructuredMesh& mesh, std::span<const double> reference,
                                   std::span<const double> u) {
  StrainDifference d;
  for (int j = 0; j < mesh.ny; ++j) {
    for (int i = 0; i < mesh.nx; ++i) {
      const SymTensor2 r = element_strain(mesh, reference, i, j);
      const SymTensor2 e = element_strain(mesh, u, i, j);
      d.max_strain = std::max({d.max_strain, std::abs(r.xx), std::abs(r.yy), std::abs(r.xy)});
      d.max_difference = std::max(
          {d.max_difference, std::abs(r.xx - e.xx), std::abs(r.yy - e.yy), std::abs(r.xy - e.xy)});
    }
  }
  return d;
}

SymTensor2 plane_stress(const SymTensor2& e, double youngs_modulus, double nu) {
  const double f = youngs_modulus / (1 - nu * nu);
  return {f * (e.xx + nu * e.yy), f * (nu * e.xx + e.yy), f * (1 - nu) * e.xy};
}

std::vector<std::uint8_t> fixed_border(const StructuredMesh& mesh) {
  std::vector<std::uint8_t> fixed(static_cast<std::size_t>(mesh.dof_count()), 0);
  for (int j = 0; j <= mesh.ny; ++j) {
    for (int i = 0; i <= mesh.nx; ++i) {
      if (i == 0 || j == 0 || i == mesh.nx || j == mesh.ny) {
        fixed[2 * mesh.node(i, j)] = fixed[2 * mesh.node(i, j) + 1] = 1;
      }
    }
  }
  return fixed;
}

}  // namespace cellmatrix
