add_library(cellmatrix_coupling STATIC simulation.cpp mechanics_phases.cpp adhesion_phases.cpp
                                       cell_sources.cpp cell_division.cpp
                                       stress_release.cpp matrix_remodelling.cpp)
target_link_libraries(cellmatrix_coupling PUBLIC cellmatrix_cpm cellmatrix_analysis
                                                 cellmatrix_substrate cellmatrix_traction
                                                 cellmatrix_adhesions cellmatrix_fields
                                                 cellmatrix_io)
cellmatrix_add_test(checkpoint_test LABEL fast SOURCES checkpoint_test.cpp
                    LIBS cellmatrix_coupling cellmatrix_scenario)
cellmatrix_add_test(cell_sources_test LABEL fast SOURCES cell_sources_test.cpp
                    LIBS cellmatrix_coupling)
cellmatrix_add_test(cell_division_test LABEL fast SOURCES cell_division_test.cpp
                    LIBS cellmatrix_coupling cellmatrix_scenario)
cellmatrix_add_test(stress_release_test LABEL fast SOURCES stress_release_test.cpp
                    LIBS cellmatrix_coupling cellmatrix_scenario)
cellmatrix_add_test(matrix_remodelling_test LABEL fast SOURCES matrix_remodelling_test.cpp
                    LIBS cellmatrix_coupling cellmatrix_scenario)
