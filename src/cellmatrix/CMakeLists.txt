# One static library per layer; a layer links only the layers below it
# (core <- lattice <- cells <- cpm; io; scenario <- coupling), see ARCHITECTURE.md.
add_subdirectory(core)
add_subdirectory(lattice)
add_subdirectory(cells)
add_subdirectory(cpm)
add_subdirectory(io)
add_subdirectory(substrate)
add_subdirectory(traction)
add_subdirectory(adhesions)
add_subdirectory(fields)
add_subdirectory(nodal)
add_subdirectory(init)
add_subdirectory(analysis)
add_subdirectory(coupling)
add_subdirectory(morphometry)
add_subdirectory(scenario)
add_subdirectory(ensemble)

add_library(cellmatrix INTERFACE)
add_library(cellmatrix::cellmatrix ALIAS cellmatrix)
target_link_libraries(cellmatrix INTERFACE cellmatrix_scenario cellmatrix_coupling cellmatrix_cpm
                                           cellmatrix_io cellmatrix_morphometry)
