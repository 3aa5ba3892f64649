// Standard receiver point sets, generated reproducibly from a mesh (for `aof eval`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <aof/mesh.h>
#include <aof/points_csv.h>

namespace aof {

enum class ReceiverSet {
  Ground,  // a plane just below the object (y = lowest y - 0.02 bounding radii), facing up
  Shell,   // outside the convex hull, 0.02 to 2 bounding radii from it, random normals
  // Where the cap model is good and a user looks (issue 13):
  Contact,  // the ground just under the object: y = lowest y - 0.01 bounding radii, within
            // 1.2 bounding radii of the centre (uniform over that disc), facing up
  Outer,    // outside the bounding sphere, 1.05 to 1.6 bounding radii from the centre
            // (uniform in distance), random normals
};

// "ground", "shell", "contact" or "outer"; Usage error otherwise.
ReceiverSet parseReceiverSet(const std::string& name);
std::vector<ReceiverPoint> makeReceiverSet(const Mesh& mesh, ReceiverSet set, std::size_t count, std::uint64_t seed);

// Writes points as CSV (x,y,z,nx,ny,nz), atomically.
void writePointsCsv(const std::string& path, const std::vector<ReceiverPoint>& points);
std::vector<ReceiverPoint> readPointsCsv(const std::string& path);

}  // namespace aof
