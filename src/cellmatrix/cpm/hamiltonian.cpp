#include "cellmatrix/cpm/hamiltonian.hpp"

namespace cellmatrix {

double Hamiltonian::total_energy(const CpmState& state) const {
  double total = 0.0;
  for (const auto& t : terms_) total += t->total_energy(state);
  return total;
}

std::vector<std::pair<std::string, double>> Hamiltonian::energy_breakdown(
    const CpmState& state) const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& t : terms_) out.emplace_back(std::string(t->name()), t->total_energy(state));
  return out;
}

}  // namespace cellmatrix
