// Receiver point files: CSV with the header x,y,z,nx,ny,nz, one receiver per row.
#pragma once

#include <array>
#include <fstream>
#include <string>

#include <glm/vec3.hpp>

namespace aof {

struct ReceiverPoint {
  glm::dvec3 position{0.0}, normal{0.0, 0.0, 1.0};  // normal is unit length
  std::array<std::string, 6> text;                  // the row's fields as written
};

// Reads rows one at a time; throws aof::Error (Input) naming file and line for a bad header,
// a missing or non-numeric field, a non-finite value or a zero-length normal.
class PointsCsvReader {
 public:
  explicit PointsCsvReader(const std::string& path);
  bool next(ReceiverPoint& point);

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_ = 0;
};

extern const char* const kPointsCsvHeader;

}  // namespace aof
