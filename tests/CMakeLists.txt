# Tests that span several layers (the per-layer unit tests live beside their sources).
cellmatrix_add_test(cli_test LABEL fast SOURCES cli_test.cpp
                    LIBS cellmatrix::cellmatrix nlohmann_json::nlohmann_json)
add_dependencies(cli_test cellmatrix_cli)
cellmatrix_add_test(sampler_equivalence_test LABEL slow SOURCES sampler_equivalence_test.cpp
                    LIBS cellmatrix::cellmatrix)
cellmatrix_add_test(stretch_orientation_test LABEL slow SOURCES stretch_orientation_test.cpp
                    LIBS cellmatrix::cellmatrix)
cellmatrix_add_test(solver_agreement_test LABEL fast SOURCES solver_agreement_test.cpp
                    LIBS cellmatrix::cellmatrix)
cellmatrix_add_test(fa_stiffness_test LABEL slow SOURCES fa_stiffness_test.cpp
                    LIBS cellmatrix::cellmatrix)
cellmatrix_add_test(nodal_cli_test LABEL fast SOURCES nodal_cli_test.cpp
                    LIBS cellmatrix::cellmatrix nlohmann_json::nlohmann_json)
add_dependencies(nodal_cli_test cellmatrix_cli)
cellmatrix_add_test(branching_compactness_test LABEL slow SOURCES branching_compactness_test.cpp
                    LIBS cellmatrix::cellmatrix)
# cellmatrix sweep end to end (threads, resume, and mpirun when MPI was found).
cellmatrix_add_test(sweep_test LABEL fast SOURCES sweep_test.cpp
                    LIBS cellmatrix_ensemble nlohmann_json::nlohmann_json)
add_dependencies(sweep_test cellmatrix_cli)
target_compile_definitions(sweep_test PRIVATE CELLMATRIX_HAVE_MPI=${CELLMATRIX_HAVE_MPI}
                                              CELLMATRIX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
cellmatrix_add_test(analyze_cli_test LABEL fast SOURCES analyze_cli_test.cpp
                    LIBS nlohmann_json::nlohmann_json)
add_dependencies(analyze_cli_test cellmatrix_cli)
# cellmatrix movie end to end (the real ffmpeg and ffprobe).
cellmatrix_add_test(movie_cli_test LABEL fast SOURCES movie_cli_test.cpp)
add_dependencies(movie_cli_test cellmatrix_cli)
# cellmatrix report end to end, rendered in headless Chromium (screenshot read with libpng).
cellmatrix_add_test(report_cli_test LABEL fast SOURCES report_cli_test.cpp LIBS PNG::PNG)
add_dependencies(report_cli_test cellmatrix_cli)
# Hostile input through the CLI (issue 15): bounds, truncation, impossible set-ups, solves.
cellmatrix_add_test(hardening_cli_test LABEL fast SOURCES hardening_cli_test.cpp LIBS ZLIB::ZLIB)
add_dependencies(hardening_cli_test cellmatrix_cli)
# The mutation fuzzer over the shipped scenarios (scripts/fuzz_scenarios.py): 300 mutants of a
# fixed seed, each through validate (and run for the small scenarios). `make fuzz` runs it for
# an hour.
add_test(NAME fuzz_scenarios
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/fuzz_scenarios.py
                 --build ${CMAKE_BINARY_DIR} --count 300 --seed 1
                 --keep ${CMAKE_BINARY_DIR}/fuzz_failures)
set_tests_properties(fuzz_scenarios PROPERTIES LABELS fast TIMEOUT 900)
