# cellmatrix._core and the cellmatrix package, assembled in BUILD/python/cellmatrix so that
# PYTHONPATH=BUILD/python imports the build tree (the install puts the same folder into the
# system's Python path).
pybind11_add_module(cellmatrix_python NO_EXTRAS src/module.cpp)
set_target_properties(cellmatrix_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/cellmatrix
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(cellmatrix_python PRIVATE cellmatrix::cellmatrix)

file(GLOB CELLMATRIX_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cellmatrix/*.py)
set(copied)
foreach(source ${CELLMATRIX_PY_SOURCES})
  get_filename_component(name ${source} NAME)
  set(target_file ${CMAKE_BINARY_DIR}/python/cellmatrix/${name})
  add_custom_command(OUTPUT ${target_file} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${target_file}
                     DEPENDS ${source})
  list(APPEND copied ${target_file})
endforeach()
add_custom_target(cellmatrix_python_package ALL DEPENDS ${copied})
add_dependencies(cellmatrix_python cellmatrix_python_package)

if(CELLMATRIX_BUILD_TESTS)
  add_test(NAME python_api
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_api PROPERTIES LABELS fast
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CELLMATRIX_BINARY=${CMAKE_BINARY_DIR}/cellmatrix;CELLMATRIX_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()

# `make install`: the package where Debian's python3 finds it (PREFIX/lib/python3.X/dist-packages,
# /usr/local/lib/python3.11/dist-packages by default).
set(CELLMATRIX_PYTHON_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/cellmatrix)
install(TARGETS cellmatrix_python LIBRARY DESTINATION ${CELLMATRIX_PYTHON_DIR})
install(FILES ${CELLMATRIX_PY_SOURCES} DESTINATION ${CELLMATRIX_PYTHON_DIR})

# The install as a user gets it: into a scratch prefix, then the CLI and `import cellmatrix`
# from there, with nothing of the build tree on the path.
if(CELLMATRIX_BUILD_TESTS)
  add_test(NAME install_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${CMAKE_BINARY_DIR}
                   ${Python3_EXECUTABLE} ${CELLMATRIX_PYTHON_DIR})
  set_tests_properties(install_tree PROPERTIES LABELS fast)
endif()

# The examples (examples/*.py), each at its --small size, writing their figures to a scratch
# folder: what a user runs first must keep working.
if(CELLMATRIX_BUILD_TESTS)
  file(GLOB CELLMATRIX_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/ch*.py)
  foreach(example ${CELLMATRIX_EXAMPLES})
    get_filename_component(stem ${example} NAME_WE)
    add_test(NAME example_${stem}
             COMMAND ${Python3_EXECUTABLE} ${example} --small
                     --out ${CMAKE_BINARY_DIR}/examples-test/${stem})
    set_tests_properties(example_${stem} PROPERTIES LABELS fast
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLCONFIGDIR=${CMAKE_BINARY_DIR}/examples-test/mpl")
  endforeach()
endif()

# The .deb of `make package` (cpack) holds what an install holds and names its dependencies.
if(CELLMATRIX_BUILD_TESTS)
  add_test(NAME deb_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/deb_test.sh
                                         ${CMAKE_BINARY_DIR})
  set_tests_properties(deb_package PROPERTIES LABELS slow)
endif()

# The notebook, executed as Jupyter would (nbconvert --execute, Debian's jupyter-nbconvert and
# python3-ipykernel), at its small size.
find_program(CELLMATRIX_JUPYTER jupyter)
if(CELLMATRIX_BUILD_TESTS AND CELLMATRIX_JUPYTER)
  add_test(NAME example_notebook
           COMMAND ${CELLMATRIX_JUPYTER} nbconvert --to notebook --execute
                   ${CMAKE_SOURCE_DIR}/examples/getting_started.ipynb
                   --output-dir ${CMAKE_BINARY_DIR}/examples-test/notebook)
  set_tests_properties(example_notebook PROPERTIES LABELS fast
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLCONFIGDIR=${CMAKE_BINARY_DIR}/examples-test/mpl;CELLMATRIX_SCENARIOS=${CMAKE_SOURCE_DIR}/scenarios;PYDEVD_DISABLE_FILE_VALIDATION=1")
endif()

# The bash completion and the man page (written at build time when help2man is installed).
if(CELLMATRIX_BUILD_TESTS AND CELLMATRIX_HELP2MAN)
  add_test(NAME completion_and_manpage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/completion_test.sh
                   ${CMAKE_BINARY_DIR}/cellmatrix ${CMAKE_SOURCE_DIR}/share/cellmatrix-completion.bash
                   ${CMAKE_BINARY_DIR}/cellmatrix.1)
  set_tests_properties(completion_and_manpage PROPERTIES LABELS fast)
endif()
