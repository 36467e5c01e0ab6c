# The Python package `hysim`: a compiled module (_hysim, pybind11) that calls hysim::runs, the code
# the `hysim` command runs, and the Python half (python/hysim/*.py: results as numpy arrays,
# plots with matplotlib). Built into <build>/python/hysim, so PYTHONPATH=<build>/python imports it
# from the build tree; installed into Debian's site directory of the prefix
# (/usr/local/lib/python3.11/dist-packages), where /usr/bin/python3 finds it.
#
# The interpreter is Debian's /usr/bin/python3 by default: numpy, matplotlib and pytest come from
# Debian's packages (python3-numpy, ...), which only that interpreter sees.
set(HYSIM_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
set(Python_EXECUTABLE ${HYSIM_PYTHON_EXECUTABLE})
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "hysim: the Python module needs ${HYSIM_PYTHON_EXECUTABLE} with its headers and pybind11 "
                      "(Debian: python3-dev pybind11-dev python3-numpy; scripts/bootstrap.sh installs them), "
                      "or configure with -DHYSIM_BUILD_PYTHON=OFF")
endif()

set(HYSIM_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE PATH "Where the package hysim is installed, relative to the prefix")
set(HYSIM_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)

# NO_EXTRAS: no link-time optimisation (the libraries it links are not LTO objects, and it would
# only add build time) and no stripping.
pybind11_add_module(_hysim NO_EXTRAS src/hysim_module.cpp src/convert.cpp src/user_automaton.cpp src/user_inclusion.cpp src/compare.cpp src/user_pwl.cpp src/user_mechanics.cpp)
target_link_libraries(_hysim PRIVATE hysim::runs hysim_warnings)
set_target_properties(_hysim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HYSIM_PYTHON_BUILD_DIR}/hysim)

# The Python half, copied beside the compiled module whenever it changes.
file(GLOB HYSIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hysim/*.py)
set(copied)
foreach(source ${HYSIM_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${HYSIM_PYTHON_BUILD_DIR}/hysim/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${HYSIM_PYTHON_BUILD_DIR}/hysim/${name}
                     DEPENDS ${source})
  list(APPEND copied ${HYSIM_PYTHON_BUILD_DIR}/hysim/${name})
endforeach()
add_custom_target(hysim_python ALL DEPENDS _hysim ${copied})

# Component python: `cmake --install <build> --component python` installs the package alone
# (scripts/install_python.sh), without the C++ libraries and headers.
install(TARGETS _hysim LIBRARY DESTINATION ${HYSIM_PYTHON_INSTALL_DIR}/hysim COMPONENT python)
install(FILES ${HYSIM_PYTHON_SOURCES} DESTINATION ${HYSIM_PYTHON_INSTALL_DIR}/hysim COMPONENT python)

if(HYSIM_BUILD_TESTS)
  # One ctest per test file, each a pytest run of the package in the build tree.
  file(GLOB HYSIM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${HYSIM_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${HYSIM_PYTHON_BUILD_DIR};HYSIM_CLI=$<TARGET_FILE:hysim>;MPLBACKEND=Agg;HYSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      LABELS python TIMEOUT 300)
  endforeach()
endif()

if(HYSIM_BUILD_EXAMPLES)
  # examples/python/*.py, each run as a user runs it; it prints "<name>: PASS" only when its own
  # check holds, and writes its plot into the test's directory.
  file(GLOB HYSIM_PYTHON_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(example ${HYSIM_PYTHON_EXAMPLES})
    get_filename_component(name ${example} NAME_WE)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/examples)
    file(MAKE_DIRECTORY ${dir})
    add_test(NAME example_python_${name} COMMAND ${Python_EXECUTABLE} ${example} ${dir})
    set_tests_properties(example_python_${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${HYSIM_PYTHON_BUILD_DIR};MPLBACKEND=Agg"
      LABELS "example;python" TIMEOUT 300
      PASS_REGULAR_EXPRESSION "(^|\n)${name}: PASS"
      FAIL_REGULAR_EXPRESSION "(^|\n)${name}: FAIL|Traceback")
  endforeach()
endif()
