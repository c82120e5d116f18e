# The generator of src/flying_edges/vtk_triangle_cases.inc: VTK's marching-cubes triangle table,
# read from the installed VTK and renumbered into Fleet's corners and edges. A project of its
# own, so that the core never sees a VTK header:
#   cmake -S scripts/gen_case_tables -B build/gen_case_tables
#   cmake --build build/gen_case_tables
#   build/gen_case_tables/gen_case_tables src/flying_edges/vtk_triangle_cases.inc
# (tests/flying_edges builds the same program and checks that the committed file is its output.)
cmake_minimum_required(VERSION 3.20)
project(fleet_gen_case_tables LANGUAGES CXX)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonDataModel)
add_executable(gen_case_tables gen_case_tables.cpp)
target_compile_features(gen_case_tables PRIVATE cxx_std_17)
target_link_libraries(gen_case_tables PRIVATE VTK::CommonDataModel)
