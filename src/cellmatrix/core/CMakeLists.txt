add_library(cellmatrix_core STATIC random.cpp param_spec.cpp param_values.cpp checkpoint_archive.cpp
                                   validate.cpp input_files.cpp memory_budget.cpp)
target_include_directories(cellmatrix_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(cellmatrix_core PUBLIC tomlplusplus::tomlplusplus fmt::fmt PRIVATE ZLIB::ZLIB)
# C++20 for every user of the headers, installed ones included.
target_compile_features(cellmatrix_core PUBLIC cxx_std_20)
# cellmatrix/core/build_info.hpp (version, git hash): rewritten only when they change.
configure_file(build_info.hpp.in ${PROJECT_BINARY_DIR}/generated/cellmatrix/core/build_info.hpp
               @ONLY)
target_include_directories(cellmatrix_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
cellmatrix_add_test(core_test LABEL fast SOURCES random_test.cpp checkpoint_archive_test.cpp
                    preconditioned_cg_test.cpp portable_exp_test.cpp
                    LIBS cellmatrix_core)
cellmatrix_add_test(core_validate_test LABEL fast SOURCES validate_test.cpp LIBS cellmatrix_core)
