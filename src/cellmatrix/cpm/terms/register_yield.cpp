#include "cellmatrix/cpm/terms/register_yield.hpp"

#include "cellmatrix/cpm/terms/yield_energy.hpp"

namespace cellmatrix {

const std::vector<YieldFactory>& yield_registry() {
  static const std::vector<YieldFactory> registry = {focal_adhesion_yield_factory()};
  return registry;
}

const YieldFactory* find_yield(const std::string& type) {
  for (const YieldFactory& f : yield_registry()) {
    if (f.spec.type == type) return &f;
  }
  return nullptr;
}

}  // namespace cellmatrix
