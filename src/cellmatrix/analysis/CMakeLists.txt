# Observers (cells.csv, frames, VTI, metrics.csv). metrics.csv evaluates the measures of
# cellmatrix_morphometry, which links only the layers below (cpm, adhesions): no cycle.
add_library(cellmatrix_analysis STATIC
  observer_files.cpp cell_table_observer.cpp adhesion_table_observer.cpp frame_observer.cpp
  lattice_vti_observer.cpp field_vti_observer.cpp substrate_vti_observer.cpp
  metrics_observer.cpp output_registry.cpp)
target_link_libraries(cellmatrix_analysis PUBLIC cellmatrix_cpm cellmatrix_io cellmatrix_adhesions
                                                 cellmatrix_morphometry)
cellmatrix_add_test(observers_test LABEL fast SOURCES observers_test.cpp LIBS cellmatrix_analysis)
cellmatrix_add_test(metrics_observer_test LABEL fast SOURCES metrics_observer_test.cpp
                    LIBS cellmatrix_analysis)
