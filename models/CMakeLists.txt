# hysim::models - example and benchmark systems, written against hysim::core as a user would.
# Every model is a .cpp in src/ with its header in include/hysim/models/.
file(GLOB HYSIM_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT HYSIM_MODEL_SOURCES)
  return()
endif()
hysim_add_library(models ${HYSIM_MODEL_SOURCES})
target_link_libraries(hysim_models PUBLIC hysim::core)
