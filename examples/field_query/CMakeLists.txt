# A consumer of the installed aofield package: reads a baked field and evaluates it at receivers,
# as an engine's tools would before handing the field to their own shaders.
#   cmake -S examples/field_query -B build-example -DCMAKE_PREFIX_PATH=INSTALL_PREFIX
cmake_minimum_required(VERSION 3.22)
project(aofield_field_query LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(aofield 0.1 REQUIRED)
add_executable(field_query main.cpp)
target_link_libraries(field_query PRIVATE aofield::aof)
# Where the package keeps the run-time GLSL (aof_runtime.h, field.vert, field.frag).
target_compile_definitions(field_query PRIVATE AOFIELD_GLSL_DIR="${aofield_GLSL_DIR}")
