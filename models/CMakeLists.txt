# hysim::models - example and benchmark systems, written against hysim::core as a user would.
# Every model is a .cpp in src/ with its header in include/hysim/models/.
file(GLOB HYSIM_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT HYSIM_MODEL_SOURCES)
  return()
endif()
add_library(hysim_models ${HYSIM_MODEL_SOURCES})
add_library(hysim::models ALIAS hysim_models)
set_target_properties(hysim_models PROPERTIES EXPORT_NAME models OUTPUT_NAME hysim_models)
target_include_directories(hysim_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hysim_models PUBLIC hysim::core PRIVATE $<BUILD_INTERFACE:hysim_warnings>)
install(TARGETS hysim_models EXPORT hysimTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
