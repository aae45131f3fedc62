// The constitutive law of the substrate's elements. The solvers assemble K from per-element
// moduli E(i, j) times the unit element matrix of ν (elastic_problem.hpp, eq. 2.4–2.6); a
// material supplies those moduli and gives an element's stress at a strain (the stress
// fields). Linear isotropic plane stress now (eq. 2.6). A strain-stiffening material (secant
// or tangent moduli updated between Newton/Picard iterations) or a viscoelastic one (state
// kept between MCS) implements the same two questions; the substrate asks nothing else.
#pragma once

#include <string_view>
#include <utility>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {

class Material {
 public:
  virtual ~Material() = default;
  virtual std::string_view name() const = 0;
  virtual double poisson_ratio() const = 0;
  // E per element (Pa) for the next linear solve.
  virtual const ElementModuli& moduli() const = 0;
  // σ of element (i, j) at the strain ε (Pa).
  virtual SymTensor2 stress(const SymTensor2& strain, int i, int j) const = 0;
};

// σ = D(E(i, j), ν) ε (eq. 2.6).
class LinearIsotropicMaterial final : public Material {
 public:
  LinearIsotropicMaterial(ElementModuli moduli, double poisson_ratio)
      : moduli_(std::move(moduli)), poisson_ratio_(poisson_ratio) {}
  std::string_view name() const override { return "linear_isotropic"; }
  double poisson_ratio() const override { return poisson_ratio_; }
  const ElementModuli& moduli() const override { return moduli_; }
  SymTensor2 stress(const SymTensor2& strain, int i, int j) const override {
    return plane_stress(strain, moduli_(i, j), poisson_ratio_);
  }

 private:
  ElementModuli moduli_;
  double poisson_ratio_;
};

}  // namespace cellmatrix
