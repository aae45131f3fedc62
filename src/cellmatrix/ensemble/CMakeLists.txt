# Parameter sweeps: the run plan and seeds, the runs.csv / summary.csv tables, run measures.
add_library(cellmatrix_ensemble STATIC sweep_plan.cpp run_table.cpp run_measures.cpp)
target_link_libraries(cellmatrix_ensemble PUBLIC cellmatrix_core cellmatrix_io
                                                 nlohmann_json::nlohmann_json)
cellmatrix_add_test(ensemble_test LABEL fast SOURCES ensemble_test.cpp LIBS cellmatrix_ensemble)
