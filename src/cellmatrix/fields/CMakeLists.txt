add_library(cellmatrix_fields STATIC reaction_diffusion.cpp)
target_link_libraries(cellmatrix_fields PUBLIC cellmatrix_lattice)
# The field alone, on a lattice without cells: its tests link nothing above lattice/.
cellmatrix_add_test(fields_test LABEL fast SOURCES reaction_diffusion_test.cpp LIBS cellmatrix_fields)
