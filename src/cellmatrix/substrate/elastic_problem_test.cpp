#include "cellmatrix/substrate/elastic_problem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

ElasticProblem uniform_problem(int nx, int ny, double e = 10e3, double nu = 0.45) {
  ElasticProblem p;
  p.mesh = {nx, ny, 2.5e-6};
  p.youngs_modulus = ElementModuli(nx, ny, e);
  p.poisson_ratio = nu;
  p.fixed = fixed_border(p.mesh);
  return p;
}

std::vector<double> random_interior_loads(const ElasticProblem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> force(-1e-6, 1e-6);  // N/m
  std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
  for (std::size_t d = 0; d < f.size(); ++d) {
    if (!p.fixed[d]) f[d] = force(rng);
  }
  return f;
}

std::vector<double> solve(LinearSolver& solver, const ElasticProblem& p,
                          const std::vector<double>& f) {
  solver.setup(p);
  std::vector<double> u(f.size(), 0.0);
  solver.solve(f, u);
  return u;
}

TEST(ElementStiffness, SymmetricWithRigidModesInTheNullSpace) {
  const ElementMatrix k = unit_element_stiffness(0.3);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 8; ++c) EXPECT_NEAR(k[r * 8 + c], k[c * 8 + r], 1e-14);
  // Translations x, y and the rotation (u = (−y, x)) at the unit square's corners.
  const double corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int mode = 0; mode < 3; ++mode) {
    double u[8];
    for (int a = 0; a < 4; ++a) {
      u[2 * a] = mode == 0 ? 1 : mode == 1 ? 0 : -corners[a][1];
      u[2 * a + 1] = mode == 0 ? 0 : mode == 1 ? 1 : corners[a][0];
    }
    for (int r = 0; r < 8; ++r) {
      double s = 0;
      for (int c = 0; c < 8; ++c) s += k[r * 8 + c] * u[c];
      EXPECT_NEAR(s, 0.0, 1e-14) << "mode " << mode;
    }
  }
  // Known entry of the plane-stress Q4 matrix: K₁₁ = E/(1−ν²)·(1/2 − ν/6) per unit thickness.
  EXPECT_NEAR(k[0], (0.5 - 0.3 / 6) / (1 - 0.09), 1e-14);
}

// Patch test: a linear displacement field is reproduced exactly and every element has the
// constant strain. With u = u_lin + w, w = 0 on the border, K w = −K u_lin must give w = 0.
TEST(Substrate, PatchTestReproducesLinearField) {
  ElasticProblem p = uniform_problem(17, 13);
  const double a = 1e-3, b = 2e-3, c = -5e-4, d = 3e-3;  // strain-like gradients
  std::vector<double> u_lin(static_cast<std::size_t>(p.mesh.dof_count()));
  for (int j = 0; j <= p.mesh.ny; ++j) {
    for (int i = 0; i <= p.mesh.nx; ++i) {
      const double x = i * p.mesh.spacing_m, y = j * p.mesh.spacing_m;
      u_lin[2 * p.mesh.node(i, j)] = a * x + b * y;
      u_lin[2 * p.mesh.node(i, j) + 1] = c * x + d * y;
    }
  }
  ElasticProblem free_problem = p;
  std::fill(free_problem.fixed.begin(), free_problem.fixed.end(), 0);
  std::vector<double> k_u(u_lin.size());
  apply_stiffness(free_problem, unit_element_stiffness(p.poisson_ratio), u_lin, k_u);
  std::vector<double> f(u_lin.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = p.fixed[i] ? 0.0 : -k_u[i];
  auto solver = make_direct_solver();
  const auto w = solve(*solver, p, f);
  for (double v : w) EXPECT_NEAR(v, 0.0, 1e-18);
  for (int j = 0; j < p.mesh.ny; ++j) {
    for (int i = 0; i < p.mesh.nx; ++i) {
      const SymTensor2 e = element_strain(p.mesh, u_lin, i, j);
      EXPECT_NEAR(e.xx, a, 1e-12);
      EXPECT_NEAR(e.yy, d, 1e-12);
      EXPECT_NEAR(e.xy, 0.5 * (b + c), 1e-12);
    }
  }
}

// The reactions at the fixed border balance the applied loads.
TEST(Substrate, ReactionsBalanceLoads) {
  ElasticProblem p = uniform_problem(20, 16);
  const auto f = random_interior_loads(p, 1);
  auto solver = make_direct_solver();
  const auto u = solve(*solver, p, f);
  ElasticProblem unconstrained = p;
  std::fill(unconstrained.fixed.begin(), unconstrained.fixed.end(), 0);
  std::vector<double> k_u(u.size());
  apply_stiffness(unconstrained, unit_element_stiffness(p.poisson_ratio), u, k_u);
  double load[2] = {0, 0}, reaction[2] = {0, 0};
  for (std::size_t d = 0; d < u.size(); ++d) {
    if (p.fixed[d]) {
      reaction[d % 2] += k_u[d];
    } else {
      load[d % 2] += f[d];
    }
  }
  // At a fixed DOF, (K u)_d is the support reaction R_d; equilibrium: ΣR + Σf = 0.
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NE(load[axis], 0.0);
    EXPECT_NEAR(reaction[axis] + load[axis], 0.0, 1e-9 * std::abs(load[axis])) << "axis " << axis;
  }
}

// A load mirror-symmetric about the vertical mid-line gives a mirror-symmetric field.
TEST(Substrate, MirrorSymmetricLoadGivesMirrorSymmetricField) {
  ElasticProblem p = uniform_problem(20, 15);
  std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
  const int j = 7;
  // Two nodes pulled towards each other, symmetric about x = 10.
  f[2 * p.mesh.node(6, j)] = 1e-6;
  f[2 * p.mesh.node(14, j)] = -1e-6;
  f[2 * p.mesh.node(8, j + 2) + 1] = 3e-7;
  f[2 * p.mesh.node(12, j + 2) + 1] = 3e-7;
  auto solver = make_direct_solver();
  const auto u = solve(*solver, p, f);
  double scale = 0;
  for (double v : u) scale = std::max(scale, std::abs(v));
  for (int jj = 0; jj <= p.mesh.ny; ++jj) {
    for (int i = 0; i <= p.mesh.nx; ++i) {
      const int mirror = p.mesh.node(p.mesh.nx - i, jj), node = p.mesh.node(i, jj);
      EXPECT_NEAR(u[2 * node], -u[2 * mirror], 1e-12 * scale);
      EXPECT_NEAR(u[2 * node + 1], u[2 * mirror + 1], 1e-12 * scale);
    }
  }
}

// Uniaxial stretch of a free plate: the uniform stress σ along d gives ε along d = σ/E and
// −νσ/E across, in every element (exact for bilinear elements), at any angle.
TEST(Substrate, UniaxialStretchGivesAnalyticStrain) {
  for (double angle : {0.0, 90.0, 30.0}) {
    ElasticProblem p = uniform_problem(24, 18, 12e3);
    p.fixed = pinned_rigid_modes(p.mesh);
    std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
    const double sigma = 1000.0;
    add_uniaxial_stretch_loads(p.mesh, sigma, angle, f);
    auto solver = make_direct_solver();
    const auto u = solve(*solver, p, f);
    const double along = sigma / 12e3, across = -0.45 * sigma / 12e3;
    for (int j = 0; j < p.mesh.ny; ++j) {
      for (int i = 0; i < p.mesh.nx; ++i) {
        const Principal e = principal_of(element_strain(p.mesh, u, i, j));
        ASSERT_NEAR(e.first, along, 1e-9) << angle;
        ASSERT_NEAR(e.second, across, 1e-9) << angle;
        // The stretch direction d = (−sin θ, cos θ) is the first principal direction.
        const double t = angle * 3.14159265358979323846 / 180;
        ASSERT_NEAR(std::abs(e.cos * -std::sin(t) + e.sin * std::cos(t)), 1.0, 1e-6);
        // … and stretch_axis_deg names that axis as an angle from +x.
        const double axis = stretch_axis_deg(angle) * 3.14159265358979323846 / 180;
        ASSERT_NEAR(std::abs(e.cos * std::cos(axis) + e.sin * std::sin(axis)), 1.0, 1e-6);
      }
    }
  }
}

// Biaxial stretch σ∥ = σ along d, σ⊥ = r·σ across: plane-stress Hooke's law gives
// ε∥ = (σ∥ − ν σ⊥)/E and ε⊥ = (σ⊥ − ν σ∥)/E in every element (exact for bilinear elements).
// r = 1 is the equibiaxial ε = σ(1 − ν)/E in every direction.
TEST(Substrate, BiaxialStretchGivesAnalyticStrain) {
  const double e_modulus = 12e3, nu = 0.45, sigma = 800.0;
  for (double ratio : {1.0, 0.5, -0.5}) {
    for (double angle : {0.0, 30.0, 90.0}) {
      ElasticProblem p = uniform_problem(20, 16, e_modulus, nu);
      p.fixed = pinned_rigid_modes(p.mesh);
      std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
      StretchProtocol protocol;
      protocol.static_stress = sigma;
      protocol.biaxial_ratio = ratio;
      protocol.angle_deg = angle;
      add_stretch_loads(p.mesh, protocol, 0.0, f);
      auto solver = make_direct_solver();
      const auto u = solve(*solver, p, f);
      const double along = (sigma - nu * ratio * sigma) / e_modulus;
      const double across = (ratio * sigma - nu * sigma) / e_modulus;
      const double t = angle * 3.14159265358979323846 / 180;
      const Vec2 d{-std::sin(t), std::cos(t)};
      for (int j = 0; j < p.mesh.ny; ++j) {
        for (int i = 0; i < p.mesh.nx; ++i) {
          const SymTensor2 e = element_strain(p.mesh, u, i, j);
          // ε projected on d and on d⊥ = (cos θ, sin θ), and the shear between them.
          const double e_dd = e.xx * d.x * d.x + 2 * e.xy * d.x * d.y + e.yy * d.y * d.y;
          const double e_pp = e.xx * d.y * d.y - 2 * e.xy * d.x * d.y + e.yy * d.x * d.x;
          const double e_dp = (e.yy - e.xx) * d.x * d.y + e.xy * (d.x * d.x - d.y * d.y);
          ASSERT_NEAR(e_dd, along, 1e-9) << ratio << " " << angle;
          ASSERT_NEAR(e_pp, across, 1e-9) << ratio << " " << angle;
          ASSERT_NEAR(e_dp, 0.0, 1e-9) << ratio << " " << angle;
        }
      }
    }
  }
}

// A static uniaxial protocol gives the uniaxial stretch's loads bit for bit (the shipped
// ch. 2–3 scenarios keep their outputs), and loads are linear in s(t).
TEST(Substrate, StaticUniaxialProtocolIsTheUniaxialStretch) {
  const StructuredMesh mesh{13, 9, 2.5e-6};
  std::vector<double> direct(static_cast<std::size_t>(mesh.dof_count()), 0.0);
  std::vector<double> protocol_loads = direct;
  add_uniaxial_stretch_loads(mesh, 700.0, 35.0, direct);
  StretchProtocol protocol;
  protocol.static_stress = 700.0;
  protocol.angle_deg = 35.0;
  add_stretch_loads(mesh, protocol, 123.4, protocol_loads);
  ASSERT_EQ(std::memcmp(direct.data(), protocol_loads.data(), direct.size() * sizeof(double)), 0);
}

// w ∈ [0, 1], starting at 0, with the stated shapes and period; s(t) = σ_static + σ_cyclic·w.
TEST(StretchProtocol, WaveformsAndStress) {
  using W = StretchWaveform;
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kSine, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kSine, 0.5), 1.0);
  EXPECT_NEAR(stretch_waveform_value(W::kSine, 0.25), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kTriangle, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kTriangle, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kTriangle, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kTriangle, 0.75), 0.5);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kSquare, 0.25), 0.0);
  EXPECT_DOUBLE_EQ(stretch_waveform_value(W::kSquare, 0.75), 1.0);
  for (W w : {W::kSine, W::kTriangle, W::kSquare}) {
    for (double c = 0.0; c < 3.0; c += 0.07) {
      const double v = stretch_waveform_value(w, c);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
      EXPECT_NEAR(v, stretch_waveform_value(w, c + 2.0), 1e-12);  // period 1 cycle
    }
  }
  StretchProtocol p;
  p.static_stress = 100.0;
  EXPECT_FALSE(p.time_dependent());
  EXPECT_DOUBLE_EQ(p.stress_at(7.0), 100.0);
  p.cyclic_stress = 400.0;
  p.period_mcs = 8.0;
  EXPECT_TRUE(p.time_dependent());
  EXPECT_DOUBLE_EQ(p.stress_at(0.0), 100.0);
  EXPECT_DOUBLE_EQ(p.stress_at(4.0), 500.0);    // half a period: the peak
  EXPECT_NEAR(p.stress_at(10.0), 300.0, 1e-9);  // a quarter into the second cycle
}

TEST(Substrate, StretchAxisIsNinetyDegreesFromTheStretchAngle) {
  EXPECT_DOUBLE_EQ(stretch_axis_deg(0.0), 90.0);
  EXPECT_DOUBLE_EQ(stretch_axis_deg(45.0), 135.0);
  EXPECT_DOUBLE_EQ(stretch_axis_deg(90.0), 0.0);
  EXPECT_DOUBLE_EQ(stretch_axis_deg(135.0), 45.0);
}

// A point-like load pattern refined 2× and 4× (same physical forces and positions): the strain
// sampled at fixed physical points converges (successive differences shrink).
TEST(Substrate, RefinementConverges) {
  std::vector<double> samples[3];
  for (int level = 0; level < 3; ++level) {
    const int r = 1 << level;
    ElasticProblem p = uniform_problem(24 * r, 24 * r);
    p.mesh.spacing_m = 2.5e-6 / r;
    std::vector<double> f(static_cast<std::size_t>(p.mesh.dof_count()), 0.0);
    // A contracting pair of forces at physical x = 8, 16 (coarse sites) on the mid line.
    f[2 * p.mesh.node(8 * r, 12 * r)] = 1e-6;
    f[2 * p.mesh.node(16 * r, 12 * r)] = -1e-6;
    auto solver = make_direct_solver();
    const auto u = solve(*solver, p, f);
    // Displacement at physical sample points (coarse node positions away from the loads).
    for (auto [i, j] : {std::pair{12, 12}, {12, 16}, {4, 12}, {20, 6}}) {
      samples[level].push_back(u[2 * p.mesh.node(i * r, j * r)]);
      samples[level].push_back(u[2 * p.mesh.node(i * r, j * r) + 1]);
    }
  }
  double d01 = 0, d12 = 0, scale = 0;
  for (std::size_t k = 0; k < samples[0].size(); ++k) {
    d01 = std::max(d01, std::abs(samples[1][k] - samples[0][k]));
    d12 = std::max(d12, std::abs(samples[2][k] - samples[1][k]));
    scale = std::max(scale, std::abs(samples[2][k]));
  }
  EXPECT_LT(d12, 0.6 * d01);
  EXPECT_LT(d12, 0.1 * scale);
}

TEST(Solvers, JacobiPcgMatchesDirectAtTightTolerance) {
  ElasticProblem p = uniform_problem(30, 22);
  for (int i = 0; i < 30 * 22; i += 7) p.youngs_modulus.set(i % 30, i / 30, 50e3);  // heterogeneous
  const auto f = random_interior_loads(p, 2);
  auto direct = make_direct_solver();
  auto pcg = make_jacobi_pcg_solver({1e-24, 100000});
  const auto a = solve(*direct, p, f);
  const auto b = solve(*pcg, p, f);
  double scale = 0, diff = 0;
  for (std::size_t d = 0; d < a.size(); ++d) {
    scale = std::max(scale, std::abs(a[d]));
    diff = std::max(diff, std::abs(a[d] - b[d]));
  }
  EXPECT_LT(diff, 1e-8 * scale);
  EXPECT_LT(relative_residual(p, f, a), 1e-12);
}

TEST(Solvers, JacobiPcgWarmStartFromSolutionStopsAtOnce) {
  ElasticProblem p = uniform_problem(20, 20);
  const auto f = random_interior_loads(p, 3);
  auto direct = make_direct_solver();
  auto u = solve(*direct, p, f);
  auto pcg = make_jacobi_pcg_solver({1e-5, 1000});
  pcg->setup(p);
  EXPECT_EQ(pcg->solve(f, u).iterations, 0);
}

}  // namespace
}  // namespace cellmatrix

namespace cellmatrix {
namespace {

// Principal values and directions against the rotation formula, at many angles.
TEST(Principal, MatchesRotatedDiagonalTensor) {
  for (double degrees = -89; degrees <= 90; degrees += 7) {
    const double a = degrees * 3.14159265358979323846 / 180, c = std::cos(a), s = std::sin(a);
    const double e1 = 0.03, e2 = -0.01;
    const SymTensor2 t{e1 * c * c + e2 * s * s, e1 * s * s + e2 * c * c, (e1 - e2) * c * s};
    const Principal p = principal_of(t);
    EXPECT_NEAR(p.first, e1, 1e-15);
    EXPECT_NEAR(p.second, e2, 1e-15);
    EXPECT_NEAR(std::abs(p.cos * c + p.sin * s), 1.0, 1e-12) << degrees;
    EXPECT_NEAR(p.cos * p.cos + p.sin * p.sin, 1.0, 1e-14);
  }
  const Principal iso = principal_of({0.02, 0.02, 0.0});
  EXPECT_EQ(iso.first, iso.second);
  const Principal y_major = principal_of({0.0, 0.05, 0.0});  // sorted: the larger is along y
  EXPECT_NEAR(y_major.first, 0.05, 1e-15);
  EXPECT_NEAR(std::abs(y_major.sin), 1.0, 1e-15);
}

}  // namespace
}  // namespace cellmatrix
