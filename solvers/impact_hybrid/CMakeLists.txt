# hysim::impact_hybrid - the hybrid strategy for impacts: event-driven between accumulations,
# Moreau–Jean through them. The one solver library built on two others.
hysim_add_library(impact_hybrid src/impact_hybrid.cpp)
target_link_libraries(hysim_impact_hybrid PUBLIC hysim::event_driven hysim::time_stepping)
