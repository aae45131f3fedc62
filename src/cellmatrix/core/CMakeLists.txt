add_library(cellmatrix_core STATIC random.cpp param_spec.cpp param_values.cpp checkpoint_archive.cpp)
target_include_directories(cellmatrix_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cellmatrix_core PUBLIC tomlplusplus::tomlplusplus fmt::fmt)
target_compile_definitions(cellmatrix_core PUBLIC CELLMATRIX_VERSION="${PROJECT_VERSION}"
                                                  CELLMATRIX_GIT_HASH="${CELLMATRIX_GIT_HASH}")
cellmatrix_add_test(core_test LABEL fast SOURCES random_test.cpp checkpoint_archive_test.cpp
                    LIBS cellmatrix_core)
