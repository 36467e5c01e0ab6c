# Installs hysim as a CMake package: find_package(hysim) gives hysim::core, hysim::solvers, ...
include(CMakePackageConfigHelpers)
install(EXPORT hysimTargets NAMESPACE hysim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hysim)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hysimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hysimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hysim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hysimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hysimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hysimConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/FindCSDP.cmake ${CMAKE_CURRENT_LIST_DIR}/FindLibCSV.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hysim)
