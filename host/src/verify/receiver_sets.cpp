#include <aof/error.h>
#include <aof/field_frame.h>
#include <aof/receiver_sets.h>
#include "util/atomic_file.h"

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

namespace aof {
namespace {

std::string format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

ReceiverPoint makePoint(const glm::dvec3& position, const glm::dvec3& normal) {
  ReceiverPoint p;
  p.position = position;
  p.normal = normal;
  p.text = {format(position.x), format(position.y), format(position.z),
            format(normal.x),   format(normal.y),   format(normal.z)};
  return p;
}

}  // namespace

ReceiverSet parseReceiverSet(const std::string& name) {
  if (name == "ground") return ReceiverSet::Ground;
  if (name == "shell") return ReceiverSet::Shell;
  if (name == "contact") return ReceiverSet::Contact;
  if (name == "outer") return ReceiverSet::Outer;
  fail(ErrorKind::Usage, "unknown point set '", name, "' (ground, shell, contact, outer)");
}

std::vector<ReceiverPoint> makeReceiverSet(const Mesh& mesh, ReceiverSet set, std::size_t count, std::uint64_t seed) {
  const FieldFrame frame = computeFieldFrame(mesh);
  const double R = frame.boundingRadius;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gaussian;
  auto unit = [&] {
    glm::dvec3 v;
    do v = {gaussian(random), gaussian(random), gaussian(random)};
    while (glm::length(v) < 1e-9);
    return glm::normalize(v);
  };
  std::vector<ReceiverPoint> points;
  points.reserve(count);
  double lowest = INFINITY;
  for (const auto& p : mesh.positions) lowest = std::min(lowest, p.y);
  if (set == ReceiverSet::Ground) {
    const double height = lowest - 0.02 * R;
    for (std::size_t i = 0; i < count; ++i) {
      const double x = frame.centre.x + R * (3.0 * uniform(random) - 1.5),
                   z = frame.centre.z + R * (3.0 * uniform(random) - 1.5);
      points.push_back(makePoint({x, height, z}, {0.0, 1.0, 0.0}));
    }
  } else if (set == ReceiverSet::Contact) {
    const double height = lowest - 0.01 * R;
    for (std::size_t i = 0; i < count; ++i) {
      const double radius = 1.2 * R * std::sqrt(uniform(random)), angle = 6.283185307179586 * uniform(random);
      points.push_back(
          makePoint({frame.centre.x + radius * std::cos(angle), height, frame.centre.z + radius * std::sin(angle)},
                    {0.0, 1.0, 0.0}));
    }
  } else if (set == ReceiverSet::Outer) {
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 w = unit();
      const double distance = R * (1.05 + 0.55 * uniform(random));
      points.push_back(makePoint(frame.centre + distance * w, unit()));
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 w = unit();
      const double distance = 0.02 * std::pow(100.0, uniform(random));  // 0.02 .. 2 bounding radii
      points.push_back(makePoint(frame.centre + R * (frame.receiverStart(w) + distance) * w, unit()));
    }
  }
  return points;
}

void writePointsCsv(const std::string& path, const std::vector<ReceiverPoint>& points) {
  std::string text = std::string(kPointsCsvHeader) + "\n";
  for (const auto& p : points)
    text += p.text[0] + "," + p.text[1] + "," + p.text[2] + "," + p.text[3] + "," + p.text[4] + "," + p.text[5] + "\n";
  writeFileAtomically(path, text);
}

std::vector<ReceiverPoint> readPointsCsv(const std::string& path) {
  PointsCsvReader reader(path);
  std::vector<ReceiverPoint> points;
  ReceiverPoint point;
  while (reader.next(point)) points.push_back(point);
  return points;
}

}  // namespace aof
