#include "cellmatrix/substrate/boundary_conditions.hpp"

#include <cmath>
#include <numbers>

namespace cellmatrix {

double stretch_axis_deg(double angle_deg) {
  const double axis = std::fmod(90.0 + angle_deg, 180.0);
  return axis < 0.0 ? axis + 180.0 : axis;
}

void add_uniaxial_stretch_loads(const StructuredMesh& mesh, double stress_pa, double angle_deg,
                                std::vector<double>& load) {
  const double angle = angle_deg * std::numbers::pi / 180.0;
  const Vec2 d{-std::sin(angle), std::cos(angle)};
  const double h = mesh.spacing_m;
  // Traction on a side with outward normal n: σ·d·(d·n); per edge of length h, half per node.
  auto add_edge = [&](int node_a, int node_b, Vec2 normal) {
    const double dn = d.x * normal.x + d.y * normal.y;
    const Vec2 force = (0.5 * stress_pa * h * dn) * d;
    for (int node : {node_a, node_b}) {
      load[2 * node] += force.x;
      load[2 * node + 1] += force.y;
    }
  };
  for (int i = 0; i < mesh.nx; ++i) {
    add_edge(mesh.node(i, 0), mesh.node(i + 1, 0), {0, -1});
    add_edge(mesh.node(i, mesh.ny), mesh.node(i + 1, mesh.ny), {0, 1});
  }
  for (int j = 0; j < mesh.ny; ++j) {
    add_edge(mesh.node(0, j), mesh.node(0, j + 1), {-1, 0});
    add_edge(mesh.node(mesh.nx, j), mesh.node(mesh.nx, j + 1), {1, 0});
  }
}

double stretch_waveform_value(StretchWaveform waveform, double cycles) {
  const double phase = cycles - std::floor(cycles);
  switch (waveform) {
    case StretchWaveform::kSine:
      return 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * phase));
    case StretchWaveform::kTriangle:
      return 1.0 - std::abs(1.0 - 2.0 * phase);
    case StretchWaveform::kSquare:
      return phase < 0.5 ? 0.0 : 1.0;
  }
  return 0.0;
}

double StretchProtocol::stress_at(double t_mcs) const {
  if (!time_dependent()) return static_stress;
  return static_stress + cyclic_stress * stretch_waveform_value(waveform, t_mcs / period_mcs);
}

void add_stretch_loads(const StructuredMesh& mesh, const StretchProtocol& protocol, double t_mcs,
                       std::vector<double>& load) {
  const double along = protocol.stress_at(t_mcs);
  add_uniaxial_stretch_loads(mesh, along, protocol.angle_deg, load);
  // Skipped when there is none: adding zeros would turn −0 loads into +0 and change bits.
  if (protocol.biaxial_ratio != 0.0) {
    add_uniaxial_stretch_loads(mesh, protocol.biaxial_ratio * along, protocol.angle_deg + 90.0,
                               load);
  }
}

std::vector<std::uint8_t> pinned_rigid_modes(const StructuredMesh& mesh) {
  std::vector<std::uint8_t> fixed(static_cast<std::size_t>(mesh.dof_count()), 0);
  const int ci = mesh.nx / 2, cj = mesh.ny / 2;
  fixed[2 * mesh.node(ci, cj)] = fixed[2 * mesh.node(ci, cj) + 1] = 1;
  fixed[2 * mesh.node(ci + 1, cj) + 1] = 1;
  return fixed;
}

}  // namespace cellmatrix
