# Interactive mode (fleet/interactive.h): strided views, the averaged pyramid, per-row min/max
# metadata and progressive sessions. Part of fleet::core (no VTK, TBB or OpenMP).
target_sources(fleet_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/row_minmax.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lowres.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/progressive.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/budget_choice.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(fleet_core PRIVATE Threads::Threads)
