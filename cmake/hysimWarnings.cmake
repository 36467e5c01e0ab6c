# One place for the warning flags every hysim target uses.
add_library(hysim_warnings INTERFACE)
target_compile_options(hysim_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
add_library(hysim::warnings ALIAS hysim_warnings)
