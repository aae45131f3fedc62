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

# `make install`: the libraries, their headers and a CMake package, so that a C++ program can
# `find_package(cellmatrix)` and link cellmatrix::cellmatrix (python/tests/install_test.sh
# builds one against the installed tree).
set(CELLMATRIX_LIBRARIES
    cellmatrix cellmatrix_core cellmatrix_lattice cellmatrix_cells cellmatrix_cpm cellmatrix_io
    cellmatrix_substrate cellmatrix_traction cellmatrix_adhesions cellmatrix_fields
    cellmatrix_nodal cellmatrix_init cellmatrix_analysis cellmatrix_coupling
    cellmatrix_morphometry cellmatrix_scenario cellmatrix_ensemble)
install(TARGETS ${CELLMATRIX_LIBRARIES} EXPORT cellmatrixTargets
        ARCHIVE DESTINATION lib/cellmatrix)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/cellmatrix DESTINATION include
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*_test*" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/generated/cellmatrix/core/build_info.hpp
        DESTINATION include/cellmatrix/core)
install(EXPORT cellmatrixTargets NAMESPACE cellmatrix:: DESTINATION lib/cmake/cellmatrix)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cellmatrixConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cellmatrixConfig.cmake
                              INSTALL_DESTINATION lib/cmake/cellmatrix)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cellmatrixConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cellmatrixConfig.cmake
              ${PROJECT_BINARY_DIR}/cellmatrixConfigVersion.cmake
        DESTINATION lib/cmake/cellmatrix)
