#include <aof/error.h>
#include <aof/field_frame.h>
#include "frame/sheet_layers.h"
#include "frame/sheet_region.h"
#include "util/kernel_math.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cmath>
#include <cstdio>

#include <algorithm>
#include <array>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace aof {

// The bake's and the runtime's thin-sheet bound are one number (aofSheetRegionWeight).
static_assert(kThinSheet == AOF_THIN_SHEET, "kThinSheet and AOF_THIN_SHEET differ");
namespace {

struct HullWithVolume {
  ConvexHull hull;
  glm::dvec3 volumeCentroid{0.0};
};

// Runs qhull on points already normalised to O(1) (qhull's precision is absolute).
bool runQhull(const std::vector<glm::dvec3>& points, HullWithVolume& result) {
  std::vector<coordT> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const auto& p : points) {
    coordinates.push_back(p.x);
    coordinates.push_back(p.y);
    coordinates.push_back(p.z);
  }
  char* errorText = nullptr;
  size_t errorSize = 0;
  FILE* errorStream = open_memstream(&errorText, &errorSize);  // qhull's messages are not ours
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, errorStream);
  char options[] = "qhull Qt";
  const int exitCode =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, options, nullptr, errorStream);
  bool ok = exitCode == 0;
  if (ok) {
    glm::dvec3 interior(0.0);
    int vertexCount = 0;
    vertexT* vertex;
    FORALLvertices {
      interior += glm::dvec3(vertex->point[0], vertex->point[1], vertex->point[2]);
      ++vertexCount;
    }
    interior /= std::max(vertexCount, 1);
    double volume = 0.0;
    glm::dvec3 moment(0.0);
    facetT* facet;
    FORALLfacets {
      result.hull.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], -facet->offset);
      glm::dvec3 corner[3];
      int corners = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (corners < 3) corner[corners] = glm::dvec3(vertex->point[0], vertex->point[1], vertex->point[2]);
        ++corners;
      }
      if (corners == 3) {
        const double tetra =
            std::fabs(glm::dot(corner[0] - interior, glm::cross(corner[1] - interior, corner[2] - interior))) / 6.0;
        volume += tetra;
        moment += tetra * (interior + corner[0] + corner[1] + corner[2]) / 4.0;
      }
    }
    ok = volume > 1e-12;
    result.volumeCentroid = ok ? moment / volume : interior;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(errorStream);
  std::free(errorText);
  return ok;
}

}  // namespace

ConvexHull computeConvexHull(const std::vector<glm::dvec3>& points) {
  HullWithVolume result;
  if (points.size() < 4 || !runQhull(points, result)) {
    ConvexHull degenerate;
    degenerate.degenerate = true;
    return degenerate;
  }
  return result.hull;
}

double hullExitDistance(const ConvexHull& hull, const glm::dvec3& origin, const glm::dvec3& direction) {
  if (hull.degenerate) return 0.0;
  double distance = std::numeric_limits<double>::infinity();
  for (const auto& plane : hull.planes) {
    const glm::dvec3 normal(plane);
    const double along = glm::dot(normal, direction);
    if (along > 0.0) distance = std::min(distance, std::max(0.0, plane.w - glm::dot(normal, origin)) / along);
  }
  return std::isfinite(distance) ? distance : 0.0;
}

namespace {

// The unit eigenvectors of a symmetric 3x3 matrix, by ascending eigenvalue (cyclic Jacobi).
std::array<glm::dvec3, 3> eigenvectorsAscending(glm::dmat3 m) {
  glm::dmat3 vectors(1.0);
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double offDiagonal = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    if (offDiagonal < 1e-30 * (m[0][0] * m[0][0] + m[1][1] * m[1][1] + m[2][2] * m[2][2]) || offDiagonal == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (m[p][q] == 0.0) continue;
        const double theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        glm::dmat3 rotation(1.0);
        rotation[p][p] = c;
        rotation[q][q] = c;
        rotation[q][p] = s;   // column q, row p
        rotation[p][q] = -s;  // column p, row q
        m = glm::transpose(rotation) * m * rotation;
        vectors = vectors * rotation;
      }
    }
  }
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return m[i][i] < m[j][j]; });
  return {glm::normalize(vectors[order[0]]), glm::normalize(vectors[order[1]]), glm::normalize(vectors[order[2]])};
}

// A sheet: the vertices within kSheetThickness bounding radii of the plane through the
// centre across their direction of least spread, and spread within it (not a needle: its
// second direction reaches 0.1 bounding radii). Returns its unit normal, or 0.
glm::dvec3 sheetNormalOf(const std::vector<glm::dvec3>& points, const glm::dvec3& centre, double radius) {
  glm::dmat3 covariance(0.0);
  for (const auto& p : points) covariance += glm::outerProduct(p - centre, p - centre);
  const std::array<glm::dvec3, 3> axes = eigenvectorsAscending(covariance);
  double thickness = 0.0, width = 0.0;
  for (const auto& p : points) {
    thickness = std::max(thickness, std::fabs(glm::dot(p - centre, axes[0])));
    width = std::max(width, std::fabs(glm::dot(p - centre, axes[1])));
  }
  return thickness <= kSheetThickness * radius && width >= 0.1 * radius ? axes[0] : glm::dvec3(0.0);
}

// A hull's planes in field units: n . x_n <= d  <=>  n . x_field <= (d - n . o_n) / radius.
ConvexHull toFieldUnits(const ConvexHull& normalisedHull, const glm::dvec3& centre, double radius) {
  ConvexHull hull;
  for (const auto& plane : normalisedHull.planes) {
    const glm::dvec3 normal(plane);
    hull.planes.emplace_back(normal, (plane.w - glm::dot(normal, centre)) / radius);
  }
  return hull;
}

}  // namespace

void sheetPlaneBasis(const glm::dvec3& N, glm::dvec3* u, glm::dvec3* v) {
  *u = glm::normalize(std::fabs(N.x) < 0.9 ? glm::cross(N, glm::dvec3(1, 0, 0)) : glm::cross(N, glm::dvec3(0, 1, 0)));
  *v = glm::cross(N, *u);
}

double FieldFrame::outlineDistance(const glm::dvec3& inPlaneDirection) const {
  if (outline.size() < 3) return 0.0;
  const glm::dvec2 d(glm::dot(inPlaneDirection, sheetU), glm::dot(inPlaneDirection, sheetV));
  const double angle = std::atan2(d.y, d.x);
  // The edge from vertex i to i + 1 spans the direction's angle (angles rise from [0]).
  std::size_t i = static_cast<std::size_t>(std::upper_bound(outlineAngles.begin(), outlineAngles.end(), angle) -
                                           outlineAngles.begin());
  i = i == 0 ? outline.size() - 1 : i - 1;
  const glm::dvec2 a = outline[i], edge = outline[(i + 1) % outline.size()] - a;
  const double across = d.x * edge.y - d.y * edge.x;
  if (!(std::fabs(across) > 0.0)) return glm::length(a);
  return std::max(0.0, (a.x * edge.y - a.y * edge.x) / across);
}

glm::dvec3 FieldFrame::lookupDirection(const glm::dvec3& w) const {
  if (!isSheet()) return w;
  const double s = glm::dot(w, sheetNormal), lookup = mathd::aofSheetLookupSine(s);
  return mathd::aofSheetLookupScale(s, lookup) * (w - s * sheetNormal) + lookup * sheetNormal;
}

glm::dvec3 FieldFrame::sampleDirection(const glm::dvec3& lookup) const {
  if (!isSheet()) return lookup;
  const double sLookup = std::clamp(glm::dot(lookup, sheetNormal), -1.0, 1.0);
  const double s = mathd::aofSheetSampleSine(sLookup);
  const glm::dvec3 inPlane = lookup - sLookup * sheetNormal;
  const double inPlaneLength = glm::length(inPlane);
  if (!(inPlaneLength > 0.0)) return lookup;
  return std::sqrt(std::max(0.0, 1.0 - s * s)) / inPlaneLength * inPlane + s * sheetNormal;
}

double FieldFrame::r0(const glm::dvec3& direction) const { return r0WithLens(direction, lensHeight); }

double FieldFrame::receiverStart(const glm::dvec3& direction) const {
  return r0WithLens(direction, kReceiverOutlineHeight);
}

double FieldFrame::r0WithLens(const glm::dvec3& direction, double height) const {
  const double hullDistance = hullExitDistance(hull, glm::dvec3(0.0), direction);
  if (!isSheet()) return hullDistance;
  const double s = glm::dot(direction, sheetNormal);
  const glm::dvec3 inPlane = direction - s * sheetNormal;
  const double inPlaneLength = glm::length(inPlane);
  if (!(inPlaneLength > 0.0)) return hullDistance;
  const double outlineDistance = this->outlineDistance(inPlane / inPlaneLength);
  // Along the lens directions the ray passes the outline so close to the sheet that Omega
  // falls from 2 pi to 0 there faster than radial samples resolve: the samples start beyond it.
  const bool lens = outlineDistance * std::fabs(s) < height * inPlaneLength;
  return lens ? std::max(hullDistance, outlineDistance / inPlaneLength) : hullDistance;
}

FieldFrame computeFieldFrame(const Mesh& mesh) {
  AOF_CHECK(!mesh.positions.empty());
  const MeshBounds box = meshBounds(mesh);
  // Normalise to O(1) around the box centre so the hull is scale and offset invariant.
  const glm::dvec3 boxCentre = box.centre();
  const double boxScale = 0.5 * glm::length(box.size());
  if (!(boxScale > 0.0) || !(boxScale > 1e-12 * glm::length(boxCentre)))
    fail(ErrorKind::Input, mesh.source, ": mesh has zero extent (all vertices coincide)");
  std::vector<glm::dvec3> normalised;
  normalised.reserve(mesh.positions.size());
  glm::dvec3 mean(0.0);
  for (const auto& p : mesh.positions) {
    normalised.push_back((p - boxCentre) / boxScale);
    mean += normalised.back();
  }
  mean /= static_cast<double>(normalised.size());

  HullWithVolume result;
  FieldFrame frame;
  const bool hasVolume = normalised.size() >= 4 && runQhull(normalised, result);
  const glm::dvec3 centreNormalised = hasVolume ? result.volumeCentroid : mean;
  frame.isVolumeCentroid = hasVolume;
  frame.centre = boxCentre + boxScale * centreNormalised;
  double radius = 0.0;
  for (const auto& p : normalised) radius = std::max(radius, glm::length(p - centreNormalised));
  frame.boundingRadius = radius * boxScale;
  if (hasVolume) {
    frame.hull = toFieldUnits(result.hull, centreNormalised, radius);
  } else {
    frame.hull.degenerate = true;
  }
  if (!(radius > 0.0)) return frame;
  const glm::dvec3 sheetNormal = sheetNormalOf(normalised, centreNormalised, radius);
  if (sheetNormal == glm::dvec3(0.0)) {
    // Not one sheet; perhaps parallel ones. Their normal: the triangles' area-weighted mean
    // normal, each turned to the largest's side (the vertices' least-spread axis tilts when
    // the layers are offset from one another).
    std::vector<glm::dvec3> areas;
    areas.reserve(mesh.triangles.size());
    glm::dvec3 largest(0.0), sum(0.0);
    for (const auto& t : mesh.triangles) {
      areas.push_back(glm::cross(normalised[t[1]] - normalised[t[0]], normalised[t[2]] - normalised[t[0]]));
      if (glm::dot(areas.back(), areas.back()) > glm::dot(largest, largest)) largest = areas.back();
    }
    for (const glm::dvec3& area : areas) sum += glm::dot(area, largest) < 0.0 ? -area : area;
    if (!(glm::length(sum) > 0.0)) return frame;
    const glm::dvec3 normal = glm::normalize(sum);
    glm::dvec3 u, v;
    sheetPlaneBasis(normal, &u, &v);
    std::vector<glm::dvec3> points;
    points.reserve(normalised.size());
    for (const auto& p : normalised) points.push_back((p - centreNormalised) / radius);
    frame.layers = sheetLayers(points, mesh.triangles, normal, u, v);
    if (frame.isLayered()) frame.layerNormal = normal;
    return frame;
  }
  // The outline in the plane's basis, field units around o; o must be strictly inside it.
  glm::dvec3 u, v;
  sheetPlaneBasis(sheetNormal, &u, &v);
  std::vector<glm::dvec2> projected;
  projected.reserve(normalised.size());
  for (const auto& p : normalised) {
    const glm::dvec3 x = (p - centreNormalised) / radius;
    projected.emplace_back(glm::dot(x, u), glm::dot(x, v));
  }
  std::vector<glm::dvec2> outline = convexHull2d(projected);
  if (outline.size() < 3) return frame;  // a line or a point: an ordinary degenerate field
  std::vector<double> angles;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const glm::dvec2 a = outline[i], b = outline[(i + 1) % outline.size()];
    if (!(a.x * b.y - a.y * b.x > 0.0)) return frame;  // o not strictly inside: no lens
  }
  const std::size_t first = static_cast<std::size_t>(
      std::min_element(outline.begin(), outline.end(),
                       [](const glm::dvec2& a, const glm::dvec2& b) { return std::atan2(a.y, a.x) < std::atan2(b.y, b.x); }) -
      outline.begin());
  std::rotate(outline.begin(), outline.begin() + first, outline.end());
  for (const auto& p : outline) angles.push_back(std::atan2(p.y, p.x));
  frame.sheetNormal = sheetNormal;
  frame.sheetU = u;
  frame.sheetV = v;
  frame.outline = std::move(outline);
  frame.outlineAngles = std::move(angles);
  SheetRegion region = sheetRegion(frame.outline, projected, mesh.triangles, kSheetFilled, AOF_SHEET_MAX_EDGES);
  frame.outlineFill = region.fill;
  frame.sheetEdges = std::move(region.edges);
  double halfThickness = 0.0;
  for (const auto& p : normalised) halfThickness = std::max(halfThickness, std::fabs(glm::dot(p - centreNormalised, sheetNormal)) / radius);
  frame.sheetHalfThickness = halfThickness;
  // A thick sheet's region stands for its faces, not its walls: only close over it.
  frame.lensHeight = halfThickness <= kThinSheet && !frame.sheetEdges.empty() ? kThinSheetLensHeight : kSheetLensHeight;
  return frame;
}

}  // namespace aof
