// Boundary conditions of the substrate.
//
// * Fixed border (thesis §2.4.2): every border node has u = 0 — fixed_border() in
//   elastic_problem.hpp.
// * Uniaxial static stretch (ch. 3): a uniform boundary stress σ·d⊗d, d = (−sin θ, cos θ)
//   (θ = 0° pulls along y, θ = 90° along −x/x), applied as consistent nodal loads: each border
//   edge of length Δx with outward normal n carries σ·Δx·d(d·n) per unit thickness, shared
//   equally by its two end nodes (so corner nodes get half from each of their two sides). This
//   is what the original code does (model-spec §3). The original then applies no Dirichlet
//   condition at all (K is singular up to rigid motions; its CG still converges because the
//   loads balance); cellmatrix instead pins the three rigid-body modes with a minimal set of
//   DOFs (both DOFs of the centre node, the y DOF of the node right of it), which carry no
//   reaction for balanced loads, so the strains are the same.
// * Biaxial and cyclic stretch (thesis §3.4 discussion, §7; issue 17): a stretch protocol
//   StretchProtocol whose boundary stress is
//       σ(t) = s(t) · (d⊗d + r · d⊥⊗d⊥),    s(t) = σ_static + σ_cyclic · w(t / P),
//   d = (−sin θ, cos θ), d⊥ = (cos θ, sin θ), r the biaxial ratio (0 uniaxial, 1 equibiaxial,
//   < 0 a compression across), P the period in MCS and w a waveform with values in [0, 1] that
//   starts at 0 (sine: (1 − cos 2πφ)/2; triangle: 1 − |1 − 2φ|; square: 1 in the second half
//   of each cycle), φ = t/P − ⌊t/P⌋. Experiments cycle between no stretch and a peak (σ_static
//   = 0) or around an offset. The loads are the superposition of two uniaxial stretches, so a
//   protocol with r = 0 and σ_cyclic = 0 is the static stretch bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {

// The axis of a stretch at `angle_deg` (the scenario's stretch_angle_deg: direction
// (−sin θ, cos θ), 0° = along y), as an angle from +x in [0, 180): 90° + θ, modulo 180.
double stretch_axis_deg(double angle_deg);

// Nodal loads (N/m, two per node: x, y) of the uniaxial stretch, added to `load`.
void add_uniaxial_stretch_loads(const StructuredMesh& mesh, double stress_pa, double angle_deg,
                                std::vector<double>& load);

enum class StretchWaveform { kSine, kTriangle, kSquare };

// w(φ) ∈ [0, 1] of a waveform at `cycles` (t/P; only its fractional part matters).
double stretch_waveform_value(StretchWaveform waveform, double cycles);

struct StretchProtocol {
  double static_stress = 0.0;  // σ_static, Pa
  double cyclic_stress = 0.0;  // σ_cyclic, Pa: s(t) rises from σ_static to σ_static + σ_cyclic
  StretchWaveform waveform = StretchWaveform::kSine;
  double period_mcs = 10.0;    // P, MCS
  double biaxial_ratio = 0.0;  // r = σ⊥ / σ∥
  double angle_deg = 0.0;      // θ

  // Whether the load changes between MCS (and so needs a solve every MCS).
  bool time_dependent() const { return cyclic_stress != 0.0; }
  // s(t) at time t (in MCS).
  double stress_at(double t_mcs) const;
};

// Nodal loads of `protocol` at time t (MCS), added to `load`.
void add_stretch_loads(const StructuredMesh& mesh, const StretchProtocol& protocol, double t_mcs,
                       std::vector<double>& load);

// The minimal set of fixed DOFs removing translations and the rotation.
std::vector<std::uint8_t> pinned_rigid_modes(const StructuredMesh& mesh);

}  // namespace cellmatrix
