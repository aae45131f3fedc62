cmake_minimum_required(VERSION 3.25)
project(cellmatrix VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CELLMATRIX_WERROR "Treat warnings as errors" OFF)
option(CELLMATRIX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CELLMATRIX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CELLMATRIX_BUILD_BENCH "Build the Google Benchmark suite" ON)
# The libFuzzer target fuzz/scenario_fuzzer (`make libfuzzer`): clang only, everything built
# with ASan + UBSan and libFuzzer's coverage instrumentation.
option(CELLMATRIX_LIBFUZZER "Build the libFuzzer target (clang; ASan + UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives on std::string operator+ at -O2/-O3
# (GCC bug 105329, fixed in GCC 13); Debian 12 ships GCC 12.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(CELLMATRIX_WERROR)
  add_compile_options(-Werror)
endif()
if(CELLMATRIX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CELLMATRIX_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CELLMATRIX_LIBFUZZER needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Freetype REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# Optional: `cellmatrix sweep` over MPI ranks (apps/cli/sweep_mpi.cpp); without MPI the sweep
# runs on threads only.
option(CELLMATRIX_MPI "Distribute sweeps over MPI ranks when MPI is found" ON)
if(CELLMATRIX_MPI)
  # FindMPI's C component needs the C language (only its wrapper is probed; no C sources).
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI COMPONENTS C)
  endif()
endif()
set(CELLMATRIX_HAVE_MPI 0)
if(MPI_C_FOUND)
  set(CELLMATRIX_HAVE_MPI 1)
endif()

# Version and git hash end up in every run folder (provenance).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CELLMATRIX_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CELLMATRIX_GIT_HASH)
  set(CELLMATRIX_GIT_HASH "unknown")
endif()
# Rerun CMake when the checked-out commit changes (HEAD, the branch it names, packed refs), so
# that the hash is never that of an older configure.
execute_process(COMMAND git rev-parse --absolute-git-dir WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CELLMATRIX_GIT_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CELLMATRIX_GIT_REF OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
foreach(file HEAD packed-refs ${CELLMATRIX_GIT_REF})
  if(CELLMATRIX_GIT_DIR AND EXISTS "${CELLMATRIX_GIT_DIR}/${file}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CELLMATRIX_GIT_DIR}/${file}")
  endif()
endforeach()

if(CELLMATRIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# cellmatrix_add_test(NAME LABEL label SOURCES ... LIBS ...)
# One GoogleTest executable; every test case becomes a ctest test carrying LABEL
# (fast: runs in the sanitizer build too; slow: statistical / long runs).
function(cellmatrix_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT CELLMATRIX_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CELLMATRIX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             CELLMATRIX_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# The Python API (python/, pybind11 from python3-pybind11): an extension module linking the
# static libraries, which are then compiled position-independent (Debian's GCC builds PIE
# executables anyway). Not in the sanitizer build (Python is not instrumented).
option(CELLMATRIX_PYTHON "Build the Python module cellmatrix._core" ON)
set(CELLMATRIX_WITH_PYTHON OFF)
if(CELLMATRIX_PYTHON AND NOT CELLMATRIX_SANITIZE)
  # Debian's interpreter, where python3-pybind11, -numpy and -pandas live (not one first on
  # PATH, e.g. a pyenv shim).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(CELLMATRIX_WITH_PYTHON ON)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "cellmatrix: no python3-pybind11/python3-dev: the Python module is not built")
  endif()
endif()

add_subdirectory(src/cellmatrix)
add_subdirectory(apps/cli)
add_subdirectory(fuzz)
if(CELLMATRIX_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(CELLMATRIX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CELLMATRIX_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# `make package`: a Debian package of the install (CLI, libraries, headers, CMake package,
# Python package, scenarios, examples) under /usr; its shared-library dependencies are found by
# dpkg-shlibdeps, the Python ones listed.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cellmatrix)
set(CPACK_PACKAGE_CONTACT "cellmatrix developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Cellular Potts Model coupled to a finite-element substrate: cell-ECM mechanics")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy, python3-pandas, fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
