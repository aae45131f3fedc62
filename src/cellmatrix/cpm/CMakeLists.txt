add_library(cellmatrix_cpm STATIC
  cpm_state.cpp hamiltonian.cpp metropolis_sampler.cpp
  terms/adhesion_term.cpp terms/chemical_terms.cpp terms/connectivity_constraint.cpp terms/durotaxis_term.cpp
  terms/kind_params.cpp terms/register_terms.cpp terms/register_yield.cpp
  terms/yield_energy.cpp)
target_link_libraries(cellmatrix_cpm PUBLIC cellmatrix_cells)
cellmatrix_add_test(cpm_test LABEL fast
  SOURCES cpm_state_test.cpp metropolis_sampler_test.cpp terms/energy_term_test.cpp terms/chemical_terms_test.cpp
          terms/connectivity_constraint_test.cpp terms/durotaxis_term_test.cpp
          terms/yield_energy_test.cpp
  LIBS cellmatrix_cpm)
