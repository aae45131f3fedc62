# Traction layer: nodal loads from the CPM configuration (thesis eq. 2.7, 3.10, 4.9,
# appendix A). Depends on cpm only; the mesh layout (node i + j·(nx+1)) is the substrate's
# StructuredMesh convention, used without linking the substrate.
add_library(cellmatrix_traction STATIC
  cell_nodes.cpp fma_traction.cpp centroid_traction.cpp hamiltonian_traction.cpp
  register_traction.cpp)
target_link_libraries(cellmatrix_traction PUBLIC cellmatrix_cpm)
cellmatrix_add_test(traction_test LABEL fast SOURCES traction_test.cpp
  LIBS cellmatrix_traction)
