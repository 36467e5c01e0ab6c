# hysim_check_test_case_names(<source>): refuses, at configure time, a test case name that ctest
# discovery would split or mangle. catch_discover_tests reads the names Catch2 lists into a CMake
# list and hands each back to Catch2 as a test spec, so in a name
#  - ';' splits it into two ctest entries whose specs match nothing;
#  - '[' opens a CMake bracket that swallows the next name into the same entry ("]" closes it);
#  - '\', '*', '"' and a leading '~' or space change what the spec matches.
# Such an entry matches nothing (and -w NoTests makes it fail) or matches a different set of cases;
# refusing the name here says which file and which name, before anything is built.
function(hysim_check_test_case_names source)
  file(READ ${source} text)
  # The matches come back as a CMake list, which the very characters looked for would break:
  # stand-ins first.
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<open-bracket>" text "${text}")
  string(REPLACE "]" "<close-bracket>" text "${text}")
  string(REGEX MATCHALL
         "(TEST_CASE|TEST_CASE_METHOD|SCENARIO|TEMPLATE_TEST_CASE|TEMPLATE_LIST_TEST_CASE)[ \t\r\n]*\\([^\"()]*\"([^\"\\\\]|\\\\.)*\""
         declarations "${text}")
  file(RELATIVE_PATH where ${PROJECT_SOURCE_DIR} ${source})
  foreach(declaration IN LISTS declarations)
    string(REGEX REPLACE "^[^\"]*\"(.*)\"$" "\\1" name "${declaration}")
    set(problems "")
    if(name MATCHES "<semicolon>")
      list(APPEND problems "a semicolon")
    endif()
    if(name MATCHES "<open-bracket>|<close-bracket>")
      list(APPEND problems "a bracket")
    endif()
    if(name MATCHES "[\\*]")
      list(APPEND problems "a backslash or an asterisk")
    endif()
    if(name MATCHES "^[~ \t]" OR name MATCHES "[ \t]$")
      list(APPEND problems "a leading '~' or blank, or a trailing blank")
    endif()
    if(problems)
      string(REPLACE "<semicolon>" ";" shown "${name}")
      string(REPLACE "<open-bracket>" "[" shown "${shown}")
      string(REPLACE "<close-bracket>" "]" shown "${shown}")
      string(REPLACE ";" ", " problems "${problems}")
      message(FATAL_ERROR
        "${where}: the test case name \"${shown}\" contains ${problems}. ctest discovery splits or "
        "mangles such names, and the entries it makes run nothing or the wrong cases. Rename the test case "
        "(';' -> ':', brackets -> parentheses).")
    endif()
  endforeach()
endfunction()
