add_executable(field_pass_bench field_pass_bench.cpp)
target_link_libraries(field_pass_bench PRIVATE aof aof_gl)

find_package(benchmark REQUIRED)
add_executable(kernel_bench kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE aof benchmark::benchmark)

add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE aof)
