# The built-in default scenario is scenarios/default.toml, compiled in so that
# `cellmatrix run` works from any directory.
set(default_scenario ${PROJECT_SOURCE_DIR}/scenarios/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scenario})
file(READ ${default_scenario} CELLMATRIX_DEFAULT_SCENARIO)
configure_file(default_scenario.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp @ONLY)

add_library(cellmatrix_scenario STATIC scenario_specs.cpp section_registry.cpp scenario_load.cpp scenario_build.cpp cpm_sections.cpp substrate_section.cpp traction_section.cpp adhesions_section.cpp
                                       fields_section.cpp expected_section.cpp nodal_section.cpp outputs_section.cpp proliferation_section.cpp run_analysis.cpp
                                       ${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp)
target_include_directories(cellmatrix_scenario PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cellmatrix_scenario PUBLIC cellmatrix_core cellmatrix_coupling
                                                 nlohmann_json::nlohmann_json
                                                 cellmatrix_init cellmatrix_nodal)
cellmatrix_add_test(scenario_test LABEL fast SOURCES scenario_test.cpp LIBS cellmatrix_scenario)
