#include <aof/error.h>
#include <aof/points_csv.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <glm/geometric.hpp>

namespace aof {

const char* const kPointsCsvHeader = "x,y,z,nx,ny,nz";

namespace {
constexpr std::size_t kMaxLineBytes = 4096;

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}
}  // namespace

PointsCsvReader::PointsCsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) fail(ErrorKind::Input, path, ": cannot open points file");
  std::string header;
  if (!std::getline(in_, header))
    fail(ErrorKind::Input, path, ": empty points file (expected header ", kPointsCsvHeader, ")");
  ++line_;
  std::string compact;
  for (char c : header)
    if (c != ' ' && c != '\t' && c != '\r') compact += c;
  if (compact.rfind("\xEF\xBB\xBF", 0) == 0) compact = compact.substr(3);  // UTF-8 byte-order mark
  if (compact != kPointsCsvHeader)
    fail(ErrorKind::Input, path, ":1: header is '", header.substr(0, 80), "', expected ", kPointsCsvHeader);
}

bool PointsCsvReader::next(ReceiverPoint& point) {
  std::string row;
  while (std::getline(in_, row)) {
    ++line_;
    if (row.size() > kMaxLineBytes)
      fail(ErrorKind::Input, path_, ":", line_, ": line longer than ", kMaxLineBytes, " bytes");
    if (trim(row).empty()) continue;
    std::stringstream fields(row);
    std::string field;
    double values[6];
    int count = 0;
    while (std::getline(fields, field, ',')) {
      if (count == 6) fail(ErrorKind::Input, path_, ":", line_, ": more than 6 fields");
      const std::string text = trim(field);
      char* end = nullptr;
      values[count] = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0')
        fail(ErrorKind::Input, path_, ":", line_, ": field ", count + 1, " '", text.substr(0, 40), "' is not a number");
      if (!std::isfinite(values[count]))
        fail(ErrorKind::Input, path_, ":", line_, ": field ", count + 1, " is not finite");
      point.text[count] = text;
      ++count;
    }
    if (count != 6)
      fail(ErrorKind::Input, path_, ":", line_, ": ", count, " fields, expected 6 (", kPointsCsvHeader, ")");
    point.position = {values[0], values[1], values[2]};
    const glm::dvec3 normal(values[3], values[4], values[5]);
    const double length = glm::length(normal);
    if (!(length > 1e-12) || !std::isfinite(length)) fail(ErrorKind::Input, path_, ":", line_, ": zero-length normal");
    point.normal = normal / length;
    return true;
  }
  return false;
}

}  // namespace aof
