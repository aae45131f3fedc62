add_executable(cellmatrix_cli main.cpp run_command.cpp run_observers.cpp describe_command.cpp progress.cpp
                              nodal_command.cpp)
set_target_properties(cellmatrix_cli PROPERTIES OUTPUT_NAME cellmatrix
                                                RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(cellmatrix_cli PRIVATE cellmatrix::cellmatrix CLI11::CLI11
                                             nlohmann_json::nlohmann_json)
# One scenario into one run folder (run_folder.cpp) serves `run` and every run of `sweep`; a
# sweep uses threads always and MPI ranks when MPI was found (sweep_mpi.cpp).
target_sources(cellmatrix_cli PRIVATE run_folder.cpp sweep_command.cpp sweep_setup.cpp sweep_runs.cpp
                                      sweep_mpi.cpp)
target_link_libraries(cellmatrix_cli PRIVATE cellmatrix_ensemble Threads::Threads)
target_compile_definitions(cellmatrix_cli PRIVATE CELLMATRIX_HAVE_MPI=${CELLMATRIX_HAVE_MPI})
if(CELLMATRIX_HAVE_MPI)
  target_link_libraries(cellmatrix_cli PRIVATE MPI::MPI_C)
endif()
# `analyze RUN_DIR`: measures of the saved lattices (analysis.csv/json).
target_sources(cellmatrix_cli PRIVATE analyze_command.cpp)
# `movie DIR`: the frames through ffmpeg (found on PATH when run).
target_sources(cellmatrix_cli PRIVATE movie_command.cpp)
# `report DIR`: a self-contained HTML page of a run or a sweep (plots: io/svg_plot).
target_sources(cellmatrix_cli PRIVATE report_command.cpp)
# `make install` (cmake --install): the CLI on PATH (PREFIX/bin).
install(TARGETS cellmatrix_cli RUNTIME DESTINATION bin)
# The shipped scenarios and the Python examples, for users of an installed cellmatrix.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenarios/ DESTINATION share/cellmatrix/scenarios)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/ DESTINATION share/cellmatrix/examples
        FILES_MATCHING PATTERN "*.py" PATTERN "*.md")
# The man page, written from the binary's own help by help2man (share/make-manpage.sh), and the
# bash completion, which reads the binary's help at completion time.
find_program(CELLMATRIX_HELP2MAN help2man)
if(CELLMATRIX_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/cellmatrix.1
                     COMMAND bash ${CMAKE_SOURCE_DIR}/share/make-manpage.sh
                             $<TARGET_FILE:cellmatrix_cli> ${CMAKE_BINARY_DIR}/cellmatrix.1
                     DEPENDS cellmatrix_cli ${CMAKE_SOURCE_DIR}/share/make-manpage.sh)
  add_custom_target(cellmatrix_manpage ALL DEPENDS ${CMAKE_BINARY_DIR}/cellmatrix.1)
  install(FILES ${CMAKE_BINARY_DIR}/cellmatrix.1 DESTINATION share/man/man1)
endif()
install(FILES ${CMAKE_SOURCE_DIR}/share/cellmatrix-completion.bash
        DESTINATION share/bash-completion/completions RENAME cellmatrix)
# The progress report on a simulated clock.
cellmatrix_add_test(progress_test LABEL fast SOURCES progress_test.cpp progress.cpp)
