cmake_minimum_required(VERSION 3.22)
project(aofield VERSION 0.1.0 LANGUAGES C CXX)

option(AOF_BUILD_TESTS "Build the test suite" ON)
option(AOF_BUILD_BENCH "Build the benchmarks" ON)
option(AOF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AOF_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(AOF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AOF_FUZZ needs clang (scripts/fuzz.sh configures it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()
if(AOF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

# Every dependency comes from Debian's packages (scripts/setup.sh); nothing is fetched.
find_package(OpenCLHeaders REQUIRED)
find_package(OpenCLHeadersCpp REQUIRED)
find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(Qhull REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(TinyGLTF REQUIRED)
# Draco (KHR_draco_mesh_compression in glTF): its shared library, linked after TinyGLTF. libdraco
# carries its own copy of tinygltf; the static archive would lend the executable that copy (to
# satisfy libtinygltf.so's stb references), and the loader's calls would then bind to it.
find_package(draco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# ---- Kernels: embedded into the library at build time, with #line markers ----
add_executable(aof_embed_kernels cmake/embed_kernels.cpp)
set(AOF_KERNEL_FILES coverage.cl fit.cl)
set(AOF_KERNEL_DEPENDS kernels/aof_types.h kernels/aof_math.h kernels/aof_runtime.h kernels/aof_device.h kernels/coverage.cl kernels/fit.cl)
set(AOF_KERNEL_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/aof_kernel_source.cpp)
add_custom_command(
  OUTPUT ${AOF_KERNEL_SOURCE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND aof_embed_kernels ${AOF_KERNEL_SOURCE} kKernelSource ${CMAKE_CURRENT_SOURCE_DIR}/kernels ${AOF_KERNEL_FILES}
  DEPENDS aof_embed_kernels ${AOF_KERNEL_DEPENDS}
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)

# ---- The library core ----
add_library(aof STATIC
  # mesh input and the meshes the bake sees
  host/src/mesh/mesh_io.cpp
  host/src/mesh/mesh_text.cpp
  host/src/mesh/obj_reader.cpp
  host/src/mesh/off_reader.cpp
  host/src/mesh/ply_reader.cpp
  host/src/mesh/stl_reader.cpp
  host/src/mesh/mesh_bounds.cpp
  host/src/mesh/mesh_hash.cpp
  host/src/mesh/mesh_topology.cpp
  host/src/mesh/primitives.cpp
  host/src/mesh/shading_vertices.cpp
  host/src/mesh/simplify.cpp
  host/src/mesh/triangle_bvh.cpp
  # METHOD.md step 1: the field frame, and the cube map's texels
  host/src/frame/field_frame.cpp
  host/src/frame/sheet_region.cpp
  host/src/frame/sheet_layers.cpp
  host/src/frame/cube_map.cpp
  # steps 2-4: sample points, depth cubes, the fit; the backends that compute them
  host/src/bake/bake_settings_table.cpp
  host/src/bake/presets.cpp
  host/src/bake/radial_samples.cpp
  host/src/bake/low_pass_filter.cpp
  host/src/bake/occluder_clusters.cpp
  host/src/bake/bake.cpp
  host/src/bake/self_occlusion.cpp
  host/src/bake/opencl/opencl_device.cpp
  host/src/bake/opencl/opencl_backend.cpp
  host/src/bake/cpu/reference_backend.cpp
  host/src/bake/cpu/embree_backend.cpp
  # the baked field: its files, the cache, the run-time evaluation
  host/src/field/field_io.cpp
  host/src/field/self_io.cpp
  host/src/field/field_cache.cpp
  host/src/field/field_evaluator.cpp
  # scenes: the file formats, what a scene needs baked, and its truth
  host/src/scene/scene_json.cpp
  host/src/scene/gltf_scene.cpp
  host/src/scene/scene_meshes.cpp
  host/src/scene/scene_plan.cpp
  host/src/scene/batch.cpp
  host/src/scene/prepared_scene.cpp
  host/src/scene/scene_receivers.cpp
  host/src/scene/scene_ground_truth.cpp
  # checking a field against ray-traced truth
  host/src/verify/ground_truth.cpp
  host/src/verify/receiver_sets.cpp
  host/src/verify/points_csv.cpp
  host/src/verify/accuracy.cpp
  host/src/util/atomic_file.cpp
  host/src/util/log.cpp
  ${AOF_KERNEL_SOURCE})
target_include_directories(aof PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/host/include>
                                      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/kernels>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                               PRIVATE host/src)
# The library's internal headers (host/src: "bake/radial_samples.h", "util/parallel.h"), for
# the project's own runtime, command line, tests and benches; not installed.
add_library(aof_internals INTERFACE)
target_include_directories(aof_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/host/src)
target_compile_definitions(aof PUBLIC GLM_FORCE_XYZW_ONLY)
target_link_libraries(aof
  PUBLIC glm::glm
  PRIVATE OpenCL::Headers OpenCL::HeadersCpp OpenCL::OpenCL OpenMeshCore OpenMeshTools Qhull::qhull_r
          nlohmann_json::nlohmann_json PkgConfig::XXHASH embree meshoptimizer::meshoptimizer TinyGLTF::TinyGLTF
          draco::draco)
find_package(Threads REQUIRED)
target_link_libraries(aof PRIVATE Threads::Threads)
# A sanitized library needs its runtime wherever it is linked, an installed consumer too.
if(AOF_SANITIZE)
  target_link_options(aof INTERFACE -fsanitize=address,undefined)
elseif(AOF_FUZZ)
  target_link_options(aof INTERFACE -fsanitize=address)
endif()

# ---- The OpenGL runtime: headless EGL context, shaders embedded like the kernels ----
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(PNG REQUIRED)
# Each shader file becomes one string constant: FILE=SYMBOL.
set(AOF_SHADERS
  gbuffer.vert=kGbufferVertSource gbuffer.frag=kGbufferFragSource field.vert=kFieldVertSource
  field.frag=kFieldFragSource screen.vert=kScreenVertSource shade.frag=kShadeFragSource)
set(AOF_SHADER_SOURCES)
foreach(entry ${AOF_SHADERS})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 shader)
  list(GET pair 1 symbol)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_${shader}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND aof_embed_kernels --raw ${out} ${symbol} ${CMAKE_CURRENT_SOURCE_DIR}/runtime_gl/shaders ${shader}
    DEPENDS aof_embed_kernels runtime_gl/shaders/${shader}
    VERBATIM)
  list(APPEND AOF_SHADER_SOURCES ${out})
endforeach()
set(AOF_RUNTIME_HEADER_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/runtime_header.cpp)
add_custom_command(
  OUTPUT ${AOF_RUNTIME_HEADER_SOURCE}
  COMMAND aof_embed_kernels --raw ${AOF_RUNTIME_HEADER_SOURCE} kRuntimeHeaderSource ${CMAKE_CURRENT_SOURCE_DIR}/kernels aof_runtime.h
  DEPENDS aof_embed_kernels kernels/aof_runtime.h
  VERBATIM)
set(AOF_GBUFFER_ENCODING_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/gbuffer_encoding.cpp)
add_custom_command(
  OUTPUT ${AOF_GBUFFER_ENCODING_SOURCE}
  COMMAND aof_embed_kernels --raw ${AOF_GBUFFER_ENCODING_SOURCE} kGbufferEncodingSource
          ${CMAKE_CURRENT_SOURCE_DIR}/runtime_gl/include/aof_gl gbuffer_encoding.h
  DEPENDS aof_embed_kernels runtime_gl/include/aof_gl/gbuffer_encoding.h
  VERBATIM)
add_library(aof_gl STATIC
  runtime_gl/src/headless_context.cpp
  runtime_gl/src/image_io.cpp
  runtime_gl/src/renderer.cpp
  runtime_gl/src/render_truth.cpp
  ${AOF_SHADER_SOURCES} ${AOF_RUNTIME_HEADER_SOURCE} ${AOF_GBUFFER_ENCODING_SOURCE})
target_include_directories(aof_gl PUBLIC runtime_gl/include)
target_link_libraries(aof_gl PUBLIC aof PRIVATE aof_internals PkgConfig::EPOXY PNG::PNG)

# ---- The command line: a library of subcommands (tests link it), and a thin main ----
add_library(aof_commands STATIC
  host/cli/cli.cpp
  host/cli/cmd_accuracy.cpp
  host/cli/cmd_bake.cpp
  host/cli/cmd_demo.cpp
  host/cli/cmd_devices.cpp
  host/cli/cmd_info.cpp
  host/cli/cmd_query.cpp
  host/cli/cmd_render.cpp
  host/cli/json_forms.cpp
  host/cli/progress_display.cpp)
target_link_libraries(aof_commands PUBLIC aof aof_gl aof_internals PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(aof_cli host/cli/main.cpp)
set_target_properties(aof_cli PROPERTIES OUTPUT_NAME aof)
target_link_libraries(aof_cli PRIVATE aof_commands)

# ---- Fuzz targets: a library the tests replay the corpus through, and libFuzzer mains ----
add_library(aof_fuzz_targets STATIC fuzz/fuzz_targets.cpp)
target_include_directories(aof_fuzz_targets PUBLIC fuzz)
target_link_libraries(aof_fuzz_targets PUBLIC aof aof_internals)
if(AOF_FUZZ)
  foreach(target field_reader self_reader scene_parser gltf_scene points_csv mesh_loader)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE aof_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# ---- Install: the command line, the library with its headers and an exported CMake package
# (find_package(aofield) -> aofield::aof), the run-time GLSL, the docs (docs/EMBEDDING.md) ----
install(TARGETS aof_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS aof EXPORT aofieldTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY host/include/aof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES kernels/aof_types.h kernels/aof_math.h kernels/aof_runtime.h kernels/aof_device.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES kernels/aof_runtime.h runtime_gl/include/aof_gl/gbuffer_encoding.h runtime_gl/shaders/field.vert
        runtime_gl/shaders/field.frag DESTINATION ${CMAKE_INSTALL_DATADIR}/aofield/glsl)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
install(EXPORT aofieldTargets NAMESPACE aofield:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aofield)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/aofieldConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/aofieldConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aofield)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aofieldConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aofieldConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aofieldConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aofield)

if(AOF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AOF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
