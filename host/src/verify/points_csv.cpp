#include <aof/error.h>
#include <aof/points_csv.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <glm/geometric.hpp>

namespace aof {

namespace {
// Bytes a terminal would act on (escape sequences, NUL) shown as \xNN in messages.
std::string printable(const std::string& text) {
  std::string shown;
  for (const unsigned char c : text) {
    if (c >= 0x20 && c < 0x7f) {
      shown += static_cast<char>(c);
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      shown += escaped;
    }
  }
  return shown;
}
}  // namespace

const char* const kPointsCsvHeader = "x,y,z,nx,ny,nz";

namespace {
constexpr std::size_t kMaxLineBytes = 4096;

// One line, failing as soon as it grows past kMaxLineBytes: std::getline on /dev/zero grew
// to 2 GB before any check could run (issue 15). False at the end of the input.
bool readBoundedLine(std::istream& in, std::string& line, const std::string& path, std::size_t lineNumber) {
  line.clear();
  std::istream::sentry ready(in, true);
  if (!ready) return false;
  std::streambuf* buffer = in.rdbuf();
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
    if (line.size() > kMaxLineBytes)
      fail(ErrorKind::Input, path, ":", lineNumber, ": line longer than ", kMaxLineBytes, " bytes");
  }
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}
}  // namespace

PointsCsvReader::PointsCsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) fail(ErrorKind::Input, path, ": cannot open points file");
  std::string header;
  if (!readBoundedLine(in_, header, path, 1))
    fail(ErrorKind::Input, path, ": empty points file (expected header ", kPointsCsvHeader, ")");
  ++line_;
  std::string compact;
  for (char c : header)
    if (c != ' ' && c != '\t' && c != '\r') compact += c;
  if (compact.rfind("\xEF\xBB\xBF", 0) == 0) compact = compact.substr(3);  // UTF-8 byte-order mark
  if (compact != kPointsCsvHeader)
    fail(ErrorKind::Input, path, ":1: header is '", printable(header.substr(0, 80)), "', expected ", kPointsCsvHeader);
}

bool PointsCsvReader::next(ReceiverPoint& point) {
  std::string row;
  while (readBoundedLine(in_, row, path_, line_ + 1)) {
    ++line_;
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
    // scaled by its largest component first: a huge normal (1e300, 0, 0) is a direction too,
    // whose length alone overflows
    glm::dvec3 normal(values[3], values[4], values[5]);
    const double largest = std::max({std::fabs(normal.x), std::fabs(normal.y), std::fabs(normal.z)});
    if (!(largest > 0.0) || !std::isfinite(largest)) fail(ErrorKind::Input, path_, ":", line_, ": zero-length normal");
    normal /= largest;
    const double length = glm::length(normal);
    if (!(length > 1e-12)) fail(ErrorKind::Input, path_, ":", line_, ": zero-length normal");
    point.normal = normal / length;
    return true;
  }
  return false;
}

}  // namespace aof
