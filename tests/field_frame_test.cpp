// The field frame: centre inside the hull, r0 from the hull, invariance to scale and offset,
// degenerate (flat) occluders.
#include <aof/error.h>
#include <aof/field_frame.h>

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "test_support.h"
#include "util/kernel_math.h"

namespace aof {
namespace {

TEST(FieldFrame, BoxHasItsCentreAndExactHullDistances) {
  const Mesh box = loadMesh("builtin:box:x=2,y=2,z=2");
  const FieldFrame frame = computeFieldFrame(box);
  EXPECT_NEAR(glm::length(frame.centre), 0.0, 1e-12);
  EXPECT_NEAR(frame.boundingRadius, std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(frame.hull.degenerate);
  // Field units: the box's half side is 1/sqrt(3) bounding radii.
  EXPECT_NEAR(frame.r0({1, 0, 0}), 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(frame.r0({0, -1, 0}), 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(frame.r0(glm::normalize(glm::dvec3(1, 1, 1))), 1.0, 1e-12);
  EXPECT_NEAR(frame.r0(glm::normalize(glm::dvec3(1, 1, 0))), std::sqrt(2.0 / 3.0), 1e-12);
}

TEST(FieldFrame, SphereHullIsNearlyTheUnitSphere) {
  const FieldFrame frame = computeFieldFrame(loadMesh("builtin:sphere"));
  for (const glm::dvec3 w : {glm::dvec3(1, 0, 0), glm::normalize(glm::dvec3(0.3, -0.5, 0.8))}) {
    EXPECT_GT(frame.r0(w), 0.995);
    EXPECT_LE(frame.r0(w), 1.0 + 1e-12);
  }
}

TEST(FieldFrame, InvariantToScaleAndOffset) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const FieldFrame reference = computeFieldFrame(mesh);
  for (const double scale : {1e-4, 1e4}) {
    Mesh moved = mesh;
    const glm::dvec3 offset(1e6, -1e6, 5e5);
    for (auto& p : moved.positions) p = p * scale + offset;
    const FieldFrame frame = computeFieldFrame(moved);
    EXPECT_NEAR(frame.boundingRadius / scale, reference.boundingRadius, 1e-6 * reference.boundingRadius);
    EXPECT_LT(glm::length((frame.centre - offset) / scale - reference.centre), 1e-6 * reference.boundingRadius);
    for (const glm::dvec3 w : {glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, -2, 0.5))})
      EXPECT_NEAR(frame.r0(w), reference.r0(w), 1e-5) << "scale " << scale;
  }
}

// woody.obj lies in z = 0: no hull volume, a sheet with normal +-z. r0 is 0 off its lens
// and the outline's distance in its plane (kThinSheetLensHeight).
TEST(FieldFrame, FlatOccluderIsASheet) {
  const Mesh woody = loadMesh(test::sharedMesh("woody.obj"));
  const FieldFrame frame = computeFieldFrame(woody);
  EXPECT_TRUE(frame.hull.degenerate);
  ASSERT_TRUE(frame.isSheet());
  EXPECT_NEAR(std::fabs(frame.sheetNormal.z), 1.0, 1e-12);
  EXPECT_EQ(frame.r0({0, 0, 1}), 0.0);
  EXPECT_EQ(frame.r0(glm::normalize(glm::dvec3(1e-4, 1e-4, 1))), 0.0);  // at the pole: crosses the outline 64+ high
  EXPECT_GT(frame.r0(glm::normalize(glm::dvec3(1, 1, 3))), 0.5);          // steep, in a thin sheet's lens all the same
  EXPECT_EQ(frame.receiverStart(glm::normalize(glm::dvec3(1, 1, 3))), 0.0);  // receiver sets: the old 0.5-high rule
  // In the plane: the distance to the outline, inside the bounding sphere.
  double farthestPlanar = 0.0;
  for (const auto& p : woody.positions) {
    const glm::dvec3 x = frame.toField(p);
    farthestPlanar = std::max(farthestPlanar, glm::length(glm::dvec2(x)));
  }
  for (double angle = 0.0; angle < 6.28; angle += 0.5) {
    const glm::dvec3 w(std::cos(angle), std::sin(angle), 0.0);
    EXPECT_GT(frame.r0(w), 0.01) << angle;
    EXPECT_LE(frame.r0(w), farthestPlanar * (1.0 + 1e-3) + 1e-9) << angle;
  }
  // Stored and sampled directions invert each other, and the plane stays the plane.
  for (const glm::dvec3 w : {glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(1, 2, 0.01)), glm::normalize(glm::dvec3(-1, 0.5, -0.4)),
                             glm::dvec3(1, 0, 0)}) {
    const glm::dvec3 lookup = frame.lookupDirection(w);
    EXPECT_NEAR(glm::length(lookup), 1.0, 1e-12);
    const glm::dvec3 back = frame.sampleDirection(lookup);
    EXPECT_NEAR(glm::length(back - w), 0.0, 1e-9);
  }
  EXPECT_GT(std::fabs(frame.lookupDirection(glm::normalize(glm::dvec3(1, 0, 0.001))).z), 0.09);  // spread: 0.001^(1/4)
  EXPECT_NEAR(frame.centre.z, 0.0, 1e-9);  // in the occluder's plane
  double farthest = 0.0;
  for (const auto& p : woody.positions) farthest = std::max(farthest, glm::length(p - frame.centre));
  EXPECT_NEAR(frame.boundingRadius, farthest, 1e-9 * farthest);
}

// Neither a sphere nor a needle is a sheet; a thin box (1e-3 of its width) is one.
TEST(FieldFrame, SheetsAreThinInOneDirectionOnly) {
  EXPECT_FALSE(computeFieldFrame(loadMesh("builtin:sphere")).isSheet());
  EXPECT_FALSE(computeFieldFrame(loadMesh("builtin:box:x=1,y=0.001,z=0.001")).isSheet());
  const FieldFrame thin = computeFieldFrame(loadMesh("builtin:box:x=1,y=1,z=0.001"));
  ASSERT_TRUE(thin.isSheet());
  EXPECT_FALSE(thin.hull.degenerate);
  EXPECT_NEAR(std::fabs(thin.sheetNormal.z), 1.0, 1e-9);
  // Up to a tenth of the bounding radius either side of the plane (a table top); not beyond.
  EXPECT_TRUE(computeFieldFrame(loadMesh("builtin:box:x=2,y=2,z=0.2")).isSheet());
  EXPECT_FALSE(computeFieldFrame(loadMesh("builtin:box:x=2,y=2,z=0.4")).isSheet());
}

// A sheet's region (sheet_region.h): the share of its convex outline its triangles cover, the
// boundary edges the runtime's Lambert sum runs over (the outline itself for a filled sheet,
// the covered cells' boundary, simplified, otherwise: holes and bays included), and the lens
// height (high for a thin sheet, whose region stands for it from any height; low for a thick
// one, whose region lies in its mid-plane).
TEST(FieldFrame, SheetRegionFollowsWhatItsTrianglesCover) {
  auto signedArea = [](const std::vector<glm::dvec4>& edges) {
    double twice = 0.0;
    for (const auto& e : edges) twice += e.x * e.w - e.y * e.z;
    return 0.5 * twice;
  };
  const FieldFrame woody = computeFieldFrame(loadMesh(test::sharedMesh("woody.obj")));
  ASSERT_TRUE(woody.isSheet());
  EXPECT_GT(woody.outlineFill, 0.6);  // a figure: its limbs leave gaps in its hull
  EXPECT_LT(woody.outlineFill, 0.8);
  EXPECT_GT(woody.sheetEdges.size(), 8u);
  EXPECT_LE(woody.sheetEdges.size(), std::size_t(AOF_SHEET_MAX_EDGES));
  EXPECT_EQ(woody.lensHeight, kThinSheetLensHeight);
  double hullArea = 0.0;
  for (std::size_t k = 0; k < woody.outline.size(); ++k) {
    const glm::dvec2 a = woody.outline[k], b = woody.outline[(k + 1) % woody.outline.size()];
    hullArea += 0.5 * (a.x * b.y - a.y * b.x);
  }
  EXPECT_NEAR(signedArea(woody.sheetEdges) / hullArea, woody.outlineFill, 0.03);
  // Both faces of a thin box cover its outline once: 1, not 2; its region is the outline.
  const FieldFrame thin = computeFieldFrame(loadMesh("builtin:box:x=2,y=1,z=0.002"));
  ASSERT_TRUE(thin.isSheet());
  EXPECT_NEAR(thin.outlineFill, 1.0, 1e-9);
  EXPECT_EQ(thin.sheetEdges.size(), thin.outline.size());
  EXPECT_LT(thin.sheetHalfThickness, kThinSheet);
  EXPECT_EQ(thin.lensHeight, kThinSheetLensHeight);
  // Steep directions over a thin sheet cross its outline high: inside its lens all the same.
  const glm::dvec3 steep = glm::normalize(glm::dvec3(1, 0, 3));
  EXPECT_NEAR(thin.r0(steep), thin.outlineDistance(glm::dvec3(1, 0, 0)) / steep.x, 1e-9);
  const FieldFrame slab = computeFieldFrame(loadMesh("builtin:box:x=2,y=2,z=0.2"));
  ASSERT_TRUE(slab.isSheet());
  EXPECT_GT(slab.sheetHalfThickness, kThinSheet);
  EXPECT_EQ(slab.lensHeight, kSheetLensHeight);
  // A square with a square hole of half its width: 3/4 of its outline, the hole a clockwise loop.
  Mesh frame;
  frame.source = "frame";
  frame.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}};
  for (std::uint32_t k = 0; k < 4; ++k) {
    const std::uint32_t next = (k + 1) % 4;
    frame.triangles.push_back({k, next, 4 + next});
    frame.triangles.push_back({k, 4 + next, 4 + k});
  }
  const FieldFrame holed = computeFieldFrame(frame);
  ASSERT_TRUE(holed.isSheet());
  EXPECT_NEAR(holed.outlineFill, 0.75, 0.02);
  const double scale = 1.0 / (holed.boundingRadius * holed.boundingRadius);  // field units
  EXPECT_NEAR(signedArea(holed.sheetEdges), 3.0 * scale, 0.02 * 3.0 * scale);
  EXPECT_LE(holed.sheetEdges.size(), 16u) << "two squares' staircases simplified to their corners";
}

// Layered sheets (sheet_layers.h): two to four thin convex flat parts in parallel planes, no
// triangle joining two; anything else stays a solid (or a sheet).
TEST(FieldFrame, ParallelFlatPartsAreLayers) {
  auto plates = [](std::vector<double> heights, bool wall, bool ring) {
    Mesh mesh;
    mesh.source = "plates";
    for (const double z : heights) {
      const auto base = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.insert(mesh.positions.end(), {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}});
      if (ring) {  // a frame: the square with a hole of half its width
        mesh.positions.insert(mesh.positions.end(), {{-0.5, -0.5, z}, {0.5, -0.5, z}, {0.5, 0.5, z}, {-0.5, 0.5, z}});
        for (std::uint32_t k = 0; k < 4; ++k) {
          const std::uint32_t next = (k + 1) % 4;
          mesh.triangles.push_back({base + k, base + next, base + 4 + next});
          mesh.triangles.push_back({base + k, base + 4 + next, base + 4 + k});
        }
      } else {
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
      }
    }
    if (wall) mesh.triangles.push_back({0, 1, 5});  // joins the first two layers
    return mesh;
  };
  const FieldFrame two = computeFieldFrame(plates({0.0, 0.5}, false, false));
  EXPECT_FALSE(two.isSheet());
  ASSERT_EQ(two.layers.size(), 2u);
  EXPECT_NEAR(std::fabs(two.layerNormal.z), 1.0, 1e-12);
  EXPECT_NEAR(std::fabs(two.layers[1].offset - two.layers[0].offset), 0.5 / two.boundingRadius, 1e-9);
  EXPECT_EQ(two.layers[0].edges.size(), 4u);
  EXPECT_TRUE(computeFieldFrame(plates({0.0, 0.3, 0.6, 0.9}, false, false)).isLayered());
  EXPECT_FALSE(computeFieldFrame(plates({0.0, 0.3, 0.6, 0.9, 1.2}, false, false)).isLayered()) << "five";
  EXPECT_FALSE(computeFieldFrame(plates({0.0, 0.5}, true, false)).isLayered()) << "a wall joins them";
  EXPECT_FALSE(computeFieldFrame(plates({0.0, 0.5}, false, true)).isLayered()) << "not convex";
  EXPECT_FALSE(computeFieldFrame(loadMesh("builtin:box:x=2,y=2,z=0.5")).isLayered());
  EXPECT_FALSE(computeFieldFrame(loadMesh("builtin:sphere")).isLayered());
  EXPECT_FALSE(computeFieldFrame(plates({0.0, 0.05}, false, false)).isLayered()) << "close: one sheet";
}

TEST(FieldFrame, ZeroExtentMeshIsAnInputError) {
  Mesh point;
  point.source = "point.obj";
  point.positions = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
  point.triangles = {{0, 1, 2}};
  EXPECT_THROW(computeFieldFrame(point), Error);
}

}  // namespace
}  // namespace aof
