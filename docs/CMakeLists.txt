# Documentation checks and the API reference (not in sanitizer builds: they test text, and the
# Release run covers them).
#
#   docs               target: the API reference from the public headers with Doxygen (and
#                      Graphviz class graphs where dot is found), into <build>/docs/html
#   docs_reference     ctest: the same build; any warning, an undocumented public declaration
#                      among them, fails it
#   tutorial_<page>    ctest: each page of docs/tutorials/ shows its program's code verbatim and
#                      what it prints (check_tutorial.py)
#   docs_cli           ctest: docs/cli.md shows each command's --help as the command prints it
find_package(Doxygen OPTIONAL_COMPONENTS dot)
if(DOXYGEN_FOUND)
  set(HYSIM_DOCS_OUTPUT ${CMAKE_CURRENT_BINARY_DIR})
  set(HYSIM_DOCS_INPUT "")
  foreach(dir core/include solvers/event_driven/include solvers/time_stepping/include solvers/impact_hybrid/include
              solvers/sdp/include solvers/pwl_exact/include models/include observers/include experiments/include)
    string(APPEND HYSIM_DOCS_INPUT " ${PROJECT_SOURCE_DIR}/${dir}")
  endforeach()
  string(APPEND HYSIM_DOCS_INPUT " ${CMAKE_CURRENT_SOURCE_DIR}/namespaces.dox")
  if(DOXYGEN_DOT_FOUND)
    set(HYSIM_DOCS_HAVE_DOT YES)
  else()
    set(HYSIM_DOCS_HAVE_DOT NO)
  endif()
  configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
            -DWARNINGS=${HYSIM_DOCS_OUTPUT}/warnings.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "API reference -> ${HYSIM_DOCS_OUTPUT}/html/index.html"
    VERBATIM)
  if(HYSIM_BUILD_TESTS)
    add_test(NAME docs_reference
             COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                     -DWARNINGS=${HYSIM_DOCS_OUTPUT}/warnings.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs_reference PROPERTIES LABELS docs TIMEOUT 300)
  endif()
else()
  message(STATUS "hysim: Doxygen not found (Debian: doxygen graphviz): no docs target, no docs_reference test")
endif()

if(HYSIM_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tutorials/check_tutorial.py)
  set(cli_commands "help=$<TARGET_FILE:hysim> --help")
  foreach(command list simulate monotonicity design observe graph reproduce experiment estimate sweep)
    list(APPEND cli_commands "help_${command}=$<TARGET_FILE:hysim> ${command} --help")
  endforeach()
  add_test(NAME docs_cli COMMAND ${check} ${CMAKE_CURRENT_SOURCE_DIR}/cli.md --root ${PROJECT_SOURCE_DIR} ${cli_commands})
  set_tests_properties(docs_cli PROPERTIES LABELS docs)
  if(HYSIM_BUILD_EXAMPLES)
    foreach(page_example 1-first-hybrid-model:hybrid_model 2-inclusion-with-your-own-law:lure_inclusion
                         3-observer-for-your-plant:pwl_observer 4-choosing-a-paradigm:paradigms)
      string(REPLACE ":" ";" pair ${page_example})
      list(GET pair 0 page)
      list(GET pair 1 example)
      add_test(NAME tutorial_${page}
               COMMAND ${check} ${CMAKE_CURRENT_SOURCE_DIR}/tutorials/${page}.md --root ${PROJECT_SOURCE_DIR}
                       "${example}=$<TARGET_FILE:example_${example}>")
      set_tests_properties(tutorial_${page} PROPERTIES LABELS "docs;example")
    endforeach()
    if(TARGET _hysim)
      add_test(NAME tutorial_5-from-python
               COMMAND ${check} ${CMAKE_CURRENT_SOURCE_DIR}/tutorials/5-from-python.md --root ${PROJECT_SOURCE_DIR}
                       "python_model=${HYSIM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/python_model.py")
      set_tests_properties(tutorial_5-from-python PROPERTIES LABELS "docs;example;python"
                           ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
    endif()
  endif()
endif()
