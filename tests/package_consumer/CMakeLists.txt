# A project outside the hysim tree that uses the installed package, as a user would.
cmake_minimum_required(VERSION 3.25)
project(hysim_package_consumer CXX)
find_package(hysim REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hysim::core hysim::event_driven hysim::time_stepping hysim::impact_hybrid hysim::sdp
                                       hysim::observers hysim::models hysim::pwl_exact hysim::experiments)
