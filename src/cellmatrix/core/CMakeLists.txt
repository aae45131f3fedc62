add_library(cellmatrix_core STATIC random.cpp param_spec.cpp param_values.cpp checkpoint_archive.cpp
                                   validate.cpp)
target_include_directories(cellmatrix_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cellmatrix_core PUBLIC tomlplusplus::tomlplusplus fmt::fmt PRIVATE ZLIB::ZLIB)
# cellmatrix/core/build_info.hpp (version, git hash): rewritten only when they change.
configure_file(build_info.hpp.in ${PROJECT_BINARY_DIR}/generated/cellmatrix/core/build_info.hpp
               @ONLY)
target_include_directories(cellmatrix_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
cellmatrix_add_test(core_test LABEL fast SOURCES random_test.cpp checkpoint_archive_test.cpp
                    preconditioned_cg_test.cpp
                    LIBS cellmatrix_core)
cellmatrix_add_test(core_validate_test LABEL fast SOURCES validate_test.cpp LIBS cellmatrix_core)
