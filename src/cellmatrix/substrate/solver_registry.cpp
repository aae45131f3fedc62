#include "cellmatrix/substrate/solver_registry.hpp"

#include <algorithm>

namespace cellmatrix {

const std::vector<SolverEntry>& solver_registry() {
  static const std::vector<SolverEntry> registry = {
      {"direct",
       "sparse Cholesky (CHOLMOD, supernodal), factorised once: exact to rounding",
       {},
       [](const IterativeSolverParams&) { return make_direct_solver(); }},
      {"multigrid",
       "CG preconditioned by matrix-free geometric multigrid, warm-started; stops at the "
       "relative residual `tolerance`; the default solver",
       {"tolerance", "max_iterations"},
       [](const IterativeSolverParams& p) { return make_multigrid_solver(p); },
       // Element strains within ≈ 1e-4 of the largest strain of the exact solution on the
       // coupled network (the accuracy bar is 1e-3; `make bench` prints the error).
       1e-3},
      {"jacobi_pcg",
       "Jacobi-preconditioned CG with the original code's rule rᵀD⁻¹r ≤ ψ·fᵀD⁻¹f (ψ = "
       "`tolerance`, original 1e-5), warm-started: to reproduce the original numbers",
       {"tolerance", "max_iterations"},
       [](const IterativeSolverParams& p) { return make_jacobi_pcg_solver(p); },
       1e-5},  // the original's ψ (model-spec: ch. 2–3)
  };
  return registry;
}

const SolverEntry* find_solver(std::string_view name) {
  for (const SolverEntry& s : solver_registry()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const SolverEntry& s : solver_registry()) names.push_back(s.name);
  return names;
}

bool SolverEntry::reads(std::string_view key) const {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::vector<std::string> keys_unread_by(const SolverEntry& solver) {
  std::vector<std::string> unread;
  for (const SolverEntry& s : solver_registry()) {
    for (const std::string& k : s.keys) {
      if (!solver.reads(k) && std::find(unread.begin(), unread.end(), k) == unread.end()) {
        unread.push_back(k);
      }
    }
  }
  return unread;
}

}  // namespace cellmatrix
