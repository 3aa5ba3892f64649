add_executable(field_pass_bench field_pass_bench.cpp)
target_link_libraries(field_pass_bench PRIVATE aof aof_internals aof_gl)

find_package(benchmark REQUIRED)
add_executable(kernel_bench kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE aof aof_internals benchmark::benchmark)

add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE aof aof_internals)

# PoCL 3.1's miscompile of the work-group layout's barrier regions, reduced (docs/BAKE.md).
find_package(OpenCLHeadersCpp REQUIRED)
add_executable(pocl_barrier_repro pocl_barrier_repro.cpp)
target_link_libraries(pocl_barrier_repro PRIVATE OpenCL::Headers OpenCL::HeadersCpp OpenCL::OpenCL)

# Where a field's error comes from: the radial model's Omega and direction halves, by distance.
add_executable(error_parts error_parts.cpp)
target_link_libraries(error_parts PRIVATE aof aof_internals)

# The exact field along receivers' radial lines, for bench/radial_forms.py's model-form study.
add_executable(radial_lines radial_lines.cpp)
target_link_libraries(radial_lines PRIVATE aof aof_internals)

# Structured error on the ground around an occluder: streaks along circles, against ray tracing.
add_executable(ground_streaks ground_streaks.cpp)
target_link_libraries(ground_streaks PRIVATE aof aof_internals)

# Self-occlusion per shading vertex: the kernel against the Embree peer and ground truth.
add_executable(self_occlusion_bench self_occlusion_bench.cpp)
target_link_libraries(self_occlusion_bench PRIVATE aof aof_internals)
