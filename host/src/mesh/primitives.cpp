#include <aof/error.h>
#include <aof/mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>

namespace aof {
namespace {

constexpr const char* kBuiltinPrefix = "builtin:";

// Parses "name:key=value,key=value" into name and numeric options.
void parseSpec(const std::string& spec, std::string& name, std::map<std::string, double>& options) {
  std::string body = spec.substr(std::string(kBuiltinPrefix).size());
  const auto colon = body.find(':');
  name = body.substr(0, colon);
  if (colon == std::string::npos) return;
  std::stringstream list(body.substr(colon + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    const auto equals = item.find('=');
    if (equals == std::string::npos) fail(ErrorKind::Usage, spec, ": option '", item, "' is not key=value");
    const std::string key = item.substr(0, equals), text = item.substr(equals + 1);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value))
      fail(ErrorKind::Usage, spec, ": option ", key, " has non-numeric value '", text, "'");
    options[key] = value;
  }
}

double option(const std::string& spec, std::map<std::string, double>& options, const std::string& key, double fallback,
              double low, double high) {
  auto found = options.find(key);
  if (found == options.end()) return fallback;
  const double value = found->second;
  if (!(value >= low && value <= high))
    fail(ErrorKind::Usage, spec, ": option ", key, "=", value, " outside [", low, ", ", high, "]");
  options.erase(found);
  return value;
}

Mesh icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh mesh;
  mesh.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : mesh.positions) p = glm::normalize(p);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      const auto index = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(glm::normalize(mesh.positions[a] + mesh.positions[b]));
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(mesh.triangles.size() * 4);
    for (const auto& tri : mesh.triangles) {
      const auto ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    mesh.triangles.swap(next);
  }
  return mesh;
}

Mesh torus(double major, double minor, int segments) {
  Mesh mesh;
  const int ringSegments = std::max(3, segments / 2);
  const double kTwoPi = 6.283185307179586;
  for (int i = 0; i < segments; ++i) {
    const double phi = kTwoPi * i / segments;
    for (int j = 0; j < ringSegments; ++j) {
      const double theta = kTwoPi * j / ringSegments;
      const double ring = major + minor * std::cos(theta);
      mesh.positions.push_back({ring * std::cos(phi), minor * std::sin(theta), ring * std::sin(phi)});
    }
  }
  auto index = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % segments) * ringSegments + (j % ringSegments));
  };
  for (int i = 0; i < segments; ++i) {
    for (int j = 0; j < ringSegments; ++j) {
      mesh.triangles.push_back({index(i, j), index(i, j + 1), index(i + 1, j)});
      mesh.triangles.push_back({index(i + 1, j), index(i, j + 1), index(i + 1, j + 1)});
    }
  }
  return mesh;
}

Mesh box(const glm::dvec3& size) {
  Mesh mesh;
  const glm::dvec3 h = 0.5 * size;
  for (int corner = 0; corner < 8; ++corner) {
    mesh.positions.push_back({corner & 1 ? h.x : -h.x, corner & 2 ? h.y : -h.y, corner & 4 ? h.z : -h.z});
  }
  // Two outward-facing triangles per side.
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

}  // namespace

bool isBuiltinMesh(const std::string& source) { return source.rfind(kBuiltinPrefix, 0) == 0; }

Mesh makeBuiltinMesh(const std::string& spec) {
  std::string name;
  std::map<std::string, double> options;
  parseSpec(spec, name, options);
  Mesh mesh;
  if (name == "sphere") {
    mesh = icosphere(static_cast<int>(option(spec, options, "subdivisions", 4, 0, 7)));
  } else if (name == "torus") {
    const double major = option(spec, options, "major", 1.0, 1e-3, 1e3);
    const double minor = option(spec, options, "minor", 0.35, 1e-4, major);
    mesh = torus(major, minor, static_cast<int>(option(spec, options, "segments", 48, 6, 1024)));
  } else if (name == "box") {
    mesh = box({option(spec, options, "x", 1.0, 1e-4, 1e4), option(spec, options, "y", 1.0, 1e-4, 1e4),
                option(spec, options, "z", 1.0, 1e-4, 1e4)});
  } else {
    fail(ErrorKind::Usage, spec, ": unknown built-in mesh '", name, "' (sphere, torus, box)");
  }
  if (!options.empty()) fail(ErrorKind::Usage, spec, ": unknown option '", options.begin()->first, "' for ", name);
  mesh.source = spec;
  return mesh;
}

}  // namespace aof
