# CHOLMOD (SuiteSparse 5.12 in Debian 12) ships no CMake package: find header and library.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(cellmatrix_substrate STATIC
  elastic_problem.cpp boundary_conditions.cpp substrate.cpp viscoelasticity.cpp hyperelastic.cpp direct_solver.cpp jacobi_pcg_solver.cpp
  multigrid/multigrid_solver.cpp solver_registry.cpp)
target_include_directories(cellmatrix_substrate PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cellmatrix_substrate PUBLIC cellmatrix_lattice PRIVATE ${CHOLMOD_LIBRARY})
cellmatrix_add_test(substrate_test LABEL fast
  SOURCES elastic_problem_test.cpp multigrid_solver_test.cpp substrate_test.cpp
          viscoelasticity_test.cpp hyperelastic_test.cpp
  LIBS cellmatrix_substrate)
