// Fuzz targets for the project's parsers of untrusted input: each takes arbitrary bytes and
// must return normally, any rejection being an aof::Error. Built as libFuzzer binaries
// (AOF_FUZZ=ON, clang) and replayed over fuzz/corpus/ by the test suite.
#pragma once

#include <cstddef>
#include <cstdint>

namespace aof::fuzz {

int fieldReader(const std::uint8_t* data, std::size_t size);
// A self-occlusion file (.aofself).
int selfReader(const std::uint8_t* data, std::size_t size);
int sceneParser(const std::uint8_t* data, std::size_t size);
// A glTF 2.0 scene, text or binary (by its first bytes), and its meshes.
int gltfScene(const std::uint8_t* data, std::size_t size);
int pointsCsv(const std::uint8_t* data, std::size_t size);
// The first byte picks the format (OBJ, PLY, STL, OFF); the rest is the file.
int meshLoader(const std::uint8_t* data, std::size_t size);

}  // namespace aof::fuzz
