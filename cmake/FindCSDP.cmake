# FindCSDP: the CSDP semidefinite programming library (Debian: libsdp-dev).
#
#   find_package(CSDP REQUIRED)
#   target_link_libraries(mylib PRIVATE CSDP::CSDP)
#
# Result variables: CSDP_FOUND, CSDP_INCLUDE_DIR (the directory holding csdp/declarations.h),
# CSDP_LIBRARY. CSDP is written against BLAS and LAPACK, so the imported target carries them
# (found with CMake's FindLAPACK) and libm as link dependencies. The shared library is preferred:
# Debian's libsdp.a is not position-independent code, so it cannot go into a shared object (the
# Python module); libsdp0, which holds libsdp.so, comes with libsdp-dev.
include(FindPackageHandleStandardArgs)

find_path(CSDP_INCLUDE_DIR NAMES csdp/declarations.h)
find_library(CSDP_LIBRARY NAMES sdp)

set(_csdp_lapack_found FALSE)
if(CSDP_INCLUDE_DIR AND CSDP_LIBRARY)
  if(CSDP_FIND_QUIETLY)
    find_package(LAPACK QUIET)
  else()
    find_package(LAPACK)
  endif()
  set(_csdp_lapack_found ${LAPACK_FOUND})
endif()

find_package_handle_standard_args(CSDP
  REQUIRED_VARS CSDP_LIBRARY CSDP_INCLUDE_DIR _csdp_lapack_found
  REASON_FAILURE_MESSAGE "CSDP needs its headers (csdp/declarations.h), libsdp and LAPACK/BLAS (Debian: apt-get install libsdp-dev)")

if(CSDP_FOUND AND NOT TARGET CSDP::CSDP)
  add_library(CSDP::CSDP UNKNOWN IMPORTED)
  set_target_properties(CSDP::CSDP PROPERTIES
    IMPORTED_LOCATION "${CSDP_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CSDP_INCLUDE_DIR}"
    IMPORTED_LINK_INTERFACE_LANGUAGES "C")
  set(_csdp_deps LAPACK::LAPACK)
  if(TARGET BLAS::BLAS)
    list(APPEND _csdp_deps BLAS::BLAS)
  endif()
  find_library(CSDP_MATH_LIBRARY m)
  if(CSDP_MATH_LIBRARY)
    list(APPEND _csdp_deps ${CSDP_MATH_LIBRARY})
  endif()
  set_property(TARGET CSDP::CSDP PROPERTY INTERFACE_LINK_LIBRARIES "${_csdp_deps}")
endif()
mark_as_advanced(CSDP_INCLUDE_DIR CSDP_LIBRARY CSDP_MATH_LIBRARY)
