find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

add_executable(aof_tests
  acap_test.cpp
  bake_sphere_test.cpp
  bake_settings_test.cpp
  bake_test.cpp
  cli_test.cpp
  cube_map_test.cpp
  evaluate_test.cpp
  field_frame_test.cpp
  field_io_test.cpp
  fuzz_corpus_test.cpp
  gl_render_test.cpp
  golden_image_test.cpp
  ground_truth_test.cpp
  kernel_reference_test.cpp
  layout_test.cpp
  mesh_io_test.cpp
  scene_test.cpp
  simplify_test.cpp
  extremes_test.cpp
  sheet_test.cpp
  inside_hull_test.cpp
  self_occlusion_test.cpp
  preset_accuracy_test.cpp
  several_occluders_test.cpp
  fit_test.cpp
  batch_test.cpp
  gltf_scene_test.cpp
  goldens.cpp
  test_support.cpp)
find_package(PNG REQUIRED)
# libdraco carries a copy of tinygltf (for its own glTF tools): Debian's libtinygltf must come
# first among the libraries the tests need (see the top-level CMakeLists.txt).
target_link_libraries(aof_tests PRIVATE aof aof_internals aof_gl aof_commands aof_fuzz_targets GTest::gtest_main nlohmann_json::nlohmann_json PNG::PNG
                                        TinyGLTF::TinyGLTF draco::draco)
target_compile_definitions(aof_tests PRIVATE
  AOF_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
  AOF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AOF_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output"
  AOF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  AOF_CLI_PATH="$<TARGET_FILE:aof_cli>")
add_dependencies(aof_tests aof_cli)

# Writes the golden files (scripts/accept_goldens.sh); the tests above only compare with them.
add_executable(aof_accept_goldens accept_goldens.cpp goldens.cpp test_support.cpp)
target_link_libraries(aof_accept_goldens PRIVATE aof aof_internals aof_gl GTest::gtest)
get_target_property(aofTestDefinitions aof_tests COMPILE_DEFINITIONS)
target_compile_definitions(aof_accept_goldens PRIVATE ${aofTestDefinitions})

# PoCL keeps compiled kernels in this cache: the first test builds, later ones reuse.
gtest_discover_tests(aof_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu;GALLIUM_DRIVER=llvmpipe")

# The coverage kernel's work-group layout (GPUs) on the CPU device: the same agreement with
# the double-precision reference path as the work-item layout CPUs run.
add_test(NAME KernelVsReference.WorkGroupLayout COMMAND aof_tests --gtest_filter=*KernelVsReference.*)
set_tests_properties(KernelVsReference.WorkGroupLayout PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu;AOF_COVERAGE_LAYOUT=group")

# The work-item layout's filter at 8 lanes (AVX2 and narrower CPUs; this machine may pick 16).
add_test(NAME KernelVsReference.EightLaneFilter COMMAND aof_tests --gtest_filter=*KernelVsReference.*)
set_tests_properties(KernelVsReference.EightLaneFilter PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu;AOF_FILTER_LANES=8")

# Self-occlusion's hemisphere mode in the work-group layout and at 8 lanes, the same checks.
set(AOF_SELF_KERNEL_TESTS SelfOcclusion.KernelAgrees*:SelfOcclusion.SharedFarField*:SelfOcclusion.InsideAClosedSphere*:SelfOcclusion.FootOfA*)
add_test(NAME SelfOcclusion.WorkGroupLayout COMMAND aof_tests --gtest_filter=${AOF_SELF_KERNEL_TESTS})
set_tests_properties(SelfOcclusion.WorkGroupLayout PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu;AOF_COVERAGE_LAYOUT=group")
add_test(NAME SelfOcclusion.EightLaneFilter COMMAND aof_tests --gtest_filter=${AOF_SELF_KERNEL_TESTS})
set_tests_properties(SelfOcclusion.EightLaneFilter PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu;AOF_FILTER_LANES=8")

# The installed package, built against by examples/field_query (issue 16 item 8).
add_test(NAME Install.ConsumerBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu")

# docs/BATCH.md's Slurm job array on a real single-node Slurm that the script starts and stops
# (issue 16 item 9); scripts/setup.sh --test (which scripts/test.sh runs) installs it.
find_program(AOF_SBATCH sbatch)
if(AOF_SBATCH)
  add_test(NAME Slurm.ArrayShardsMatchOneProcess COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:aof_cli>)
  set_tests_properties(Slurm.ArrayShardsMatchOneProcess PROPERTIES TIMEOUT 600
    ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;AOF_KERNEL_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache;AOF_DEVICE=cpu")
else()
  message(STATUS "sbatch not found: Slurm.ArrayShardsMatchOneProcess not registered (scripts/setup.sh --test installs slurm-wlm and munge)")
endif()
