add_library(cellmatrix_lattice STATIC neighbourhood.cpp lattice.cpp)
target_link_libraries(cellmatrix_lattice PUBLIC cellmatrix_core)
cellmatrix_add_test(lattice_test LABEL fast SOURCES lattice_test.cpp LIBS cellmatrix_lattice)
