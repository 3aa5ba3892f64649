// glTF 2.0 scenes through tinygltf: the node tree flattened into scene objects, meshes read
// from their accessors with every offset, stride and index checked before it is used
// (tinygltf checks the JSON, not what the accessors point at).
#include <aof/error.h>
#include "util/log.h"
#include <aof/scene.h>

#include "scene/scene_options.h"

#include <tiny_gltf.h>

#include <draco/compression/decode.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace aof {
namespace {

// Files a glTF may name (itself, its buffers, its images): bounded like mesh files, so a
// hostile URI (a device, a huge file) cannot stall or exhaust the process.
constexpr std::uint64_t kMaxFileBytes = 1ull << 30;
constexpr std::size_t kMaxObjects = 4096;  // as scene files
constexpr std::size_t kMaxTriangles = 1u << 26;

// Anything that exists "exists", so that a folder or a device named as a buffer reaches
// readBoundedFile and is refused as not a regular file (not as "File not found").
bool boundedFileExists(const std::string& path, void*) {
  std::error_code error;
  return std::filesystem::exists(path, error);
}

std::string unexpandedPath(const std::string& path, void*) { return path; }

bool readBoundedFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    if (err) *err += path + ": not a regular file\n";
    return false;
  }
  const std::uint64_t size = std::filesystem::file_size(path, error);
  if (error || size > kMaxFileBytes) {
    if (err) *err += path + ": unreadable or larger than 1 GiB\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(size);
  in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
  if (!in && size > 0) {
    if (err) *err += path + ": read failed\n";
    return false;
  }
  return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not supported\n";
  return false;
}

// Images are irrelevant to occlusion: not decoded.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string file) : model_(model), file_(std::move(file)) {}

  template <typename... Parts>
  [[noreturn]] void error(const Parts&... parts) const {
    fail(ErrorKind::Input, file_, ": ", parts...);
  }

  // The accessor's elements as doubles, `components` per element, after checking that it
  // lies inside its buffer view and buffer.
  std::vector<double> accessor(int index, int type, const std::string& use, std::initializer_list<int> componentTypes,
                               const char* componentNames) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
      error(use, ": accessor ", index, " does not exist");
    const tinygltf::Accessor& a = model_.accessors[index];
    const std::string name = "accessors[" + std::to_string(index) + "] (" + use + ")";
    if (a.sparse.isSparse) error(name, ": sparse accessors are not supported");
    if (a.type != type)
      error(name, ": type ", a.type, ", expected ",
            type == TINYGLTF_TYPE_VEC3 ? "VEC3" : (type == TINYGLTF_TYPE_VEC4 ? "VEC4" : "SCALAR"));
    if (std::find(componentTypes.begin(), componentTypes.end(), a.componentType) == componentTypes.end())
      error(name, ": component type ", a.componentType, ", expected ", componentNames);
    const int componentBytes = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    if (a.count == 0) return {};
    if (a.count > (1u << 28)) error(name, ": count ", a.count, " too large");
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
      error(name, ": buffer view ", a.bufferView, " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[a.bufferView];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
      error(name, ": buffer ", view.buffer, " does not exist");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    const std::uint64_t elementBytes = static_cast<std::uint64_t>(componentBytes) * components;
    const std::uint64_t stride = view.byteStride ? view.byteStride : elementBytes;
    if (stride < elementBytes || stride > 252) error(name, ": byte stride ", view.byteStride, " invalid");
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      error(name, ": buffer view ", a.bufferView, " lies outside its buffer (", data.size(), " bytes)");
    if (a.byteOffset > view.byteLength ||
        (a.count - 1) * stride + elementBytes > view.byteLength - a.byteOffset)  // count and stride are bounded
      error(name, ": ", a.count, " elements from offset ", a.byteOffset, " overrun buffer view ", a.bufferView, " (",
            view.byteLength, " bytes)");
    const unsigned char* base = data.data() + view.byteOffset + a.byteOffset;
    std::vector<double> values(a.count * components);
    for (std::size_t i = 0; i < a.count; ++i) {
      for (int c = 0; c < components; ++c) {
        const unsigned char* at = base + i * stride + static_cast<std::size_t>(c) * componentBytes;
        values[i * components + c] = component(at, a.componentType);
      }
    }
    if (a.normalized) {
      // Normalised integers (KHR_mesh_quantization): to [0, 1] or [-1, 1], glTF 2.0 3.11.
      double scale = 1.0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: scale = 127.0; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: scale = 255.0; break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: scale = 32767.0; break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: scale = 65535.0; break;
        default: error(name, ": normalized is only for byte and short components");
      }
      for (double& value : values) value = std::max(value / scale, -1.0);
    }
    return values;
  }

  // EXT_mesh_gpu_instancing: the node's instance transforms (T R S each, in the node's
  // frame), or none when the node has no such extension.
  std::vector<glm::dmat4> gpuInstances(const tinygltf::Node& node, const std::string& where) const {
    const auto found = node.extensions.find("EXT_mesh_gpu_instancing");
    if (found == node.extensions.end()) return {};
    const std::string use = where + ".extensions.EXT_mesh_gpu_instancing";
    const tinygltf::Value& attributes = found->second.Get("attributes");
    if (!attributes.IsObject()) error(use, ": no attributes");
    auto read = [&](const char* name, int type, std::initializer_list<int> componentTypes) -> std::vector<double> {
      if (!attributes.Has(name)) return {};
      const tinygltf::Value& index = attributes.Get(name);
      if (!index.IsNumber() && !index.IsInt()) error(use, ".attributes.", name, ": not an accessor index");
      return accessor(index.GetNumberAsInt(), type, use + " " + name, componentTypes, "FLOAT or normalised integers");
    };
    const std::vector<double> t = read("TRANSLATION", TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    const std::vector<double> r = read("ROTATION", TINYGLTF_TYPE_VEC4,
                                       {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                        TINYGLTF_COMPONENT_TYPE_SHORT});
    const std::vector<double> s = read("SCALE", TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    const std::size_t count = std::max({t.size() / 3, r.size() / 4, s.size() / 3});
    if ((!t.empty() && t.size() != 3 * count) || (!r.empty() && r.size() != 4 * count) ||
        (!s.empty() && s.size() != 3 * count))
      error(use, ": TRANSLATION, ROTATION and SCALE have different counts");
    if (count > kMaxObjects) error(use, ": ", count, " instances (at most ", kMaxObjects, ")");
    std::vector<glm::dmat4> instances;
    for (std::size_t i = 0; i < count; ++i) {
      glm::dmat4 m(1.0);
      if (!t.empty()) m = glm::translate(m, glm::dvec3(t[3 * i], t[3 * i + 1], t[3 * i + 2]));
      if (!r.empty()) {
        const glm::dquat q(r[4 * i + 3], r[4 * i], r[4 * i + 1], r[4 * i + 2]);  // glTF stores x, y, z, w
        if (!(glm::length(q) > 1e-6)) error(use, ": ROTATION ", i, " is not a rotation");
        m = m * glm::mat4_cast(glm::normalize(q));
      }
      if (!s.empty()) m = glm::scale(m, glm::dvec3(s[3 * i], s[3 * i + 1], s[3 * i + 2]));
      instances.push_back(m);
    }
    return instances;
  }

  // The bytes of buffer view `index`, checked against its buffer.
  std::pair<const unsigned char*, std::size_t> bufferViewBytes(int index, const std::string& use) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.bufferViews.size())
      error(use, ": buffer view ", index, " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[index];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model_.buffers.size())
      error(use, ": buffer ", view.buffer, " does not exist");
    const std::vector<unsigned char>& data = model_.buffers[view.buffer].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      error(use, ": buffer view ", index, " lies outside its buffer (", data.size(), " bytes)");
    return {data.data() + view.byteOffset, view.byteLength};
  }

  // KHR_draco_mesh_compression: the primitive's positions (3 per vertex) and triangle corners,
  // decoded from its buffer view with Draco; the accessors only describe the decoded data.
  void dracoPrimitive(const tinygltf::Value& extension, const std::string& where, std::vector<double>& xyz,
                      std::vector<std::uint32_t>& corners) const {
    const std::string use = where + ".extensions.KHR_draco_mesh_compression";
    const tinygltf::Value& view = extension.Get("bufferView");
    const tinygltf::Value& attributes = extension.Get("attributes");
    if (!view.IsNumber() && !view.IsInt()) error(use, ": no bufferView");
    if (!attributes.IsObject() || !attributes.Has("POSITION") ||
        !(attributes.Get("POSITION").IsInt() || attributes.Get("POSITION").IsNumber()))
      error(use, ": no POSITION attribute id");
    const int positionId = attributes.Get("POSITION").GetNumberAsInt();
    const auto [bytes, size] = bufferViewBytes(view.GetNumberAsInt(), use);
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes), size);
    draco::Decoder decoder;
    std::unique_ptr<draco::Mesh> decoded;
    try {
      auto result = decoder.DecodeMeshFromBuffer(&buffer);
      if (!result.ok()) error(use, ": Draco could not decode it (", result.status().error_msg_string(), ")");
      decoded = std::move(result).value();
    } catch (const std::bad_alloc&) {
      error(use, ": Draco ran out of memory decoding it");
    }
    if (!decoded) error(use, ": Draco decoded no mesh");
    const draco::PointAttribute* position =
        positionId >= 0 ? decoded->GetAttributeByUniqueId(static_cast<std::uint32_t>(positionId)) : nullptr;
    if (!position || position->attribute_type() != draco::GeometryAttribute::POSITION || position->num_components() != 3)
      error(use, ": attribute ", positionId, " is not a 3-component POSITION in the Draco mesh");
    const std::size_t points = decoded->num_points();
    if (points > (1u << 28) || decoded->num_faces() > kMaxTriangles)
      error(use, ": ", points, " points and ", decoded->num_faces(), " faces: too many");
    xyz.resize(3 * points);
    for (std::size_t i = 0; i < points; ++i) {
      float value[3];
      if (!position->ConvertValue<float>(position->mapped_index(draco::PointIndex(static_cast<std::uint32_t>(i))), 3,
                                         value))
        error(use, ": POSITION of point ", i, " unreadable");
      for (int k = 0; k < 3; ++k) xyz[3 * i + k] = value[k];
    }
    corners.clear();
    corners.reserve(3 * static_cast<std::size_t>(decoded->num_faces()));
    for (draco::FaceIndex f(0); f < decoded->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t corner = decoded->face(f)[k].value();
        if (corner >= points) error(use, ": face ", f.value(), " names point ", corner, " of ", points);
        corners.push_back(corner);
      }
  }

  void appendPositions(const std::vector<double>& xyz, const std::string& where, Mesh& mesh) const {
    for (std::size_t i = 0; i < xyz.size() / 3; ++i) {
      const glm::dvec3 point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z) ||
          std::fabs(point.x) > 1e30 || std::fabs(point.y) > 1e30 || std::fabs(point.z) > 1e30)
        error(where, ": vertex ", i, " has a non-finite or huge coordinate");
      mesh.positions.push_back(point);
    }
  }

  void addTriangle(Mesh& mesh, const std::string& where, std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    if (a == b || b == c || a == c) return;  // degenerate, as the mesh readers drop them
    if (mesh.triangles.size() >= kMaxTriangles) error(where, ": more than ", kMaxTriangles, " triangles");
    mesh.triangles.push_back({a, b, c});
  }

  // All triangles of a mesh's primitives, in the mesh's own coordinates.
  Mesh mesh(int index) const {
    const tinygltf::Mesh& m = model_.meshes[index];
    Mesh mesh;
    mesh.source = file_ + "#meshes[" + std::to_string(index) + "]" + (m.name.empty() ? "" : " (" + m.name + ")");
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = m.primitives[p];
      const std::string where = "meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]";
      const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
        continue;  // points and lines occlude nothing
      std::vector<double> xyz;
      std::vector<std::uint32_t> corners;
      const auto draco = primitive.extensions.find("KHR_draco_mesh_compression");
      if (draco != primitive.extensions.end()) {
        // Draco decodes triangles, from a list or a strip alike.
        dracoPrimitive(draco->second, where, xyz, corners);
        const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
        appendPositions(xyz, where, mesh);
        for (std::size_t i = 0; i + 2 < corners.size(); i += 3)
          addTriangle(mesh, where, first + corners[i], first + corners[i + 1], first + corners[i + 2]);
        continue;
      }
      const auto position = primitive.attributes.find("POSITION");
      if (position == primitive.attributes.end()) error(where, ": no POSITION attribute");
      xyz = accessor(position->second, TINYGLTF_TYPE_VEC3, where + " POSITION",
                     {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                      TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                     "FLOAT or (KHR_mesh_quantization) byte or short");
      const std::size_t vertices = xyz.size() / 3;
      if (primitive.indices >= 0) {
        const std::vector<double> indices =
            accessor(primitive.indices, TINYGLTF_TYPE_SCALAR, where + " indices",
                     {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                     "unsigned integers");
        for (double value : indices) {
          if (!(value < static_cast<double>(vertices)))
            error(where, ": index ", static_cast<std::uint64_t>(value), " >= ", vertices, " vertices");
          corners.push_back(static_cast<std::uint32_t>(value));
        }
      } else {
        for (std::size_t i = 0; i < vertices; ++i) corners.push_back(static_cast<std::uint32_t>(i));
      }
      const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
      appendPositions(xyz, where, mesh);
      auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        addTriangle(mesh, where, first + a, first + b, first + c);
      };
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (std::size_t i = 0; i + 2 < corners.size(); i += 3) add(corners[i], corners[i + 1], corners[i + 2]);
      } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < corners.size(); ++i)
          i % 2 ? add(corners[i + 1], corners[i], corners[i + 2]) : add(corners[i], corners[i + 1], corners[i + 2]);
      } else {
        for (std::size_t i = 1; i + 1 < corners.size(); ++i) add(corners[0], corners[i], corners[i + 1]);
      }
    }
    return mesh;
  }

  glm::dmat4 localTransform(const tinygltf::Node& node, const std::string& where) const {
    auto finite = [&](const std::vector<double>& values, std::size_t size, const char* key) {
      if (values.empty()) return false;
      if (values.size() != size) error(where, ".", key, ": expected ", size, " numbers");
      for (double v : values)
        if (!std::isfinite(v) || std::fabs(v) > 1e7) error(where, ".", key, ": a non-finite or huge number");
      return true;
    };
    if (finite(node.matrix, 16, "matrix")) {
      // glTF: a matrix is affine and stands alone (no TRS beside it)
      if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty())
        error(where, ".matrix: given with translation, rotation or scale (glTF allows one or the other)");
      if (node.matrix[3] != 0.0 || node.matrix[7] != 0.0 || node.matrix[11] != 0.0 || node.matrix[15] != 1.0)
        error(where, ".matrix: projective (its last row is not 0 0 0 1)");
      return glm::make_mat4(node.matrix.data());  // column-major, as glTF
    }
    glm::dmat4 transform(1.0);
    if (finite(node.translation, 3, "translation"))
      transform = glm::translate(transform, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (finite(node.rotation, 4, "rotation")) {
      const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // glTF: x, y, z, w
      if (!(glm::length(q) > 1e-9)) error(where, ".rotation: zero quaternion");
      transform = transform * glm::mat4_cast(glm::normalize(q));
    }
    if (finite(node.scale, 3, "scale"))
      transform = glm::scale(transform, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return transform;
  }

  glm::vec3 baseColour(int meshIndex) const {
    for (const auto& primitive : model_.meshes[meshIndex].primitives) {
      if (primitive.material < 0 || static_cast<std::size_t>(primitive.material) >= model_.materials.size()) continue;
      const auto& factor = model_.materials[primitive.material].pbrMetallicRoughness.baseColorFactor;
      if (factor.size() >= 3 && std::isfinite(factor[0]) && std::isfinite(factor[1]) && std::isfinite(factor[2]))
        return glm::clamp(glm::vec3(factor[0], factor[1], factor[2]), 0.0f, 1.0f);
    }
    return glm::vec3(0.8f);
  }

  const tinygltf::Model& model() const { return model_; }
  const std::string& file() const { return file_; }

 private:
  template <typename T>
  static double load(const unsigned char* at) {
    T value;
    std::memcpy(&value, at, sizeof value);  // buffers need not be aligned
    return static_cast<double>(value);
  }
  static double component(const unsigned char* at, int type) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_BYTE: return load<std::int8_t>(at);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<std::uint8_t>(at);
      case TINYGLTF_COMPONENT_TYPE_SHORT: return load<std::int16_t>(at);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<std::uint16_t>(at);
      case TINYGLTF_COMPONENT_TYPE_INT: return load<std::int32_t>(at);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(at);
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(at);
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: return load<double>(at);
      default: return 0.0;
    }
  }

  const tinygltf::Model& model_;
  std::string file_;
};

// A rigid transform with uniform positive scale, when the matrix is one.
bool asSimilarity(const glm::dmat4& m, SceneObject& object) {
  const glm::dmat3 linear(m);
  const double determinant = glm::determinant(linear);
  if (!(determinant > 0)) return false;
  const double scale = std::cbrt(determinant);
  const glm::dmat3 rotation = linear / scale;
  const glm::dmat3 gram = glm::transpose(rotation) * rotation;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(gram[i][j] - (i == j ? 1.0 : 0.0)) > 1e-6) return false;
  object.rotation = glm::normalize(glm::quat_cast(rotation));
  object.scale = scale;
  return true;
}

// The objects' world bounding box.
void objectBounds(const Scene& scene, const std::map<std::string, Mesh>& meshes, glm::dvec3& low, glm::dvec3& high) {
  low = glm::dvec3(std::numeric_limits<double>::infinity());
  high = glm::dvec3(-std::numeric_limits<double>::infinity());
  for (const SceneObject& object : scene.objects) {
    const MeshBounds box = meshBounds(meshes.at(object.mesh));
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 p((corner & 1) ? box.high.x : box.low.x, (corner & 2) ? box.high.y : box.low.y,
                         (corner & 4) ? box.high.z : box.low.z);
      low = glm::min(low, object.toWorld(p));
      high = glm::max(high, object.toWorld(p));
    }
  }
}

// A file's camera keeps its eye and direction; its target (what the renderer's depth range
// and render-space origin follow, 1 unit ahead as placeCamera leaves it) moves to the depth of
// the objects' centre, so that a camera 1500 units away does not clip everything at 1000.
void aimAtObjects(Scene& scene, const std::map<std::string, Mesh>& meshes) {
  glm::dvec3 low, high;
  objectBounds(scene, meshes, low, high);
  const glm::dvec3 forward = glm::normalize(scene.target - scene.eye);
  const double depth = glm::dot(0.5 * (low + high) - scene.eye, forward);
  const double radius = 0.5 * glm::length(high - low);
  scene.target = scene.eye + std::max(depth, std::max(radius, 1e-6)) * forward;
}

// Whether some object receives another's occlusion (a caster and a receiver other than it).
bool anyReceiverForACaster(const Scene& scene) {
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    for (std::size_t j = 0; j < scene.objects.size(); ++j)
      if (j != k && scene.objects[k].casts && scene.objects[j].receives) return true;
  return false;
}

// Most glTF assets are one model and nothing it could shadow: a ground (centred on the world
// origin, as every ground is) at the objects' lowest point, reaching three of their extents
// beyond them, so that a render shows the model standing on something (issue 16).
void addGroundUnderObjects(Scene& scene, const std::map<std::string, Mesh>& meshes) {
  glm::dvec3 low, high;
  objectBounds(scene, meshes, low, high);
  const double extent = std::max(high.x - low.x, high.z - low.z);
  const double reach = std::max({std::fabs(low.x), std::fabs(high.x), std::fabs(low.z), std::fabs(high.z)});
  scene.hasGround = true;
  scene.groundAdded = true;
  scene.groundHeight = low.y;
  scene.groundSize = std::max(2.0 * (reach + 3.0 * extent), 1e-6);
}

// A camera framing every object, for a glTF without one: the objects' world bounding box
// seen from above and in front.
void frameObjects(Scene& scene, const std::map<std::string, Mesh>& meshes) {
  glm::dvec3 low, high;
  objectBounds(scene, meshes, low, high);
  const glm::dvec3 centre = 0.5 * (low + high);
  const double radius = std::max(0.5 * glm::length(high - low), 1e-6);
  // The nearest distance at which every corner of the box lies within 90% of the view (a long
  // model fills the image; its bounding sphere would leave it small in the middle).
  const glm::dvec3 back = glm::normalize(glm::dvec3(0.6, 0.5, 1.0)), forward = -back;
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0, 1, 0))), up = glm::cross(right, forward);
  const double tanV = 0.9 * std::tan(glm::radians(0.5 * scene.fovYDegrees));
  const double tanH = tanV * static_cast<double>(scene.width) / scene.height;
  double distance = 0.1 * radius;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 c = glm::dvec3((corner & 1) ? high.x : low.x, (corner & 2) ? high.y : low.y,
                                    (corner & 4) ? high.z : low.z) - centre;
    const double depth = glm::dot(c, forward);
    distance = std::max({distance, std::fabs(glm::dot(c, right)) / tanH - depth, std::fabs(glm::dot(c, up)) / tanV - depth});
  }
  scene.target = centre;
  scene.eye = centre + back * distance;
  scene.up = {0.0, 1.0, 0.0};
}

// The scene's camera from a node with a perspective camera (glTF cameras look down their
// local -z with +y up); false when the node has none or it is unusable.
bool placeCamera(const tinygltf::Model& model, const tinygltf::Node& node, const glm::dmat4& world, Scene& scene) {
  if (node.camera < 0 || static_cast<std::size_t>(node.camera) >= model.cameras.size() ||
      model.cameras[node.camera].type != "perspective")
    return false;
  const auto& perspective = model.cameras[node.camera].perspective;
  const glm::dvec3 eye(world[3]);
  const glm::dvec3 forward = glm::dmat3(world) * glm::dvec3(0, 0, -1), up = glm::dmat3(world) * glm::dvec3(0, 1, 0);
  const double fov = glm::degrees(perspective.yfov);
  if (!(glm::length(glm::cross(forward, up)) > 1e-9 && fov >= 1 && fov <= 170)) return false;
  scene.eye = eye;
  scene.target = eye + glm::normalize(forward);  // aimAtObjects moves it to the objects' depth
  scene.up = glm::normalize(up);
  scene.fovYDegrees = fov;
  // The file's clip planes (glTF: zfar absent means infinite; kept at the renderer's default).
  if (perspective.znear > 0.0 && std::isfinite(perspective.znear)) scene.clipNear = perspective.znear;
  if (perspective.zfar > perspective.znear && std::isfinite(perspective.zfar)) scene.clipFar = perspective.zfar;
  if (perspective.aspectRatio > 0.1 && perspective.aspectRatio < 10)
    scene.height = std::max(1, static_cast<int>(std::lround(scene.width / perspective.aspectRatio)));
  return true;
}

// The object a node with a mesh places, its mesh read into `meshes` under the object's mesh
// name the first time; nullopt (with a warning) when the mesh has no triangles.
std::optional<SceneObject> nodeObject(const GltfReader& reader, const tinygltf::Node& node, const std::string& where,
                                      const glm::dmat4& world, std::map<std::string, Mesh>& meshes) {
  if (static_cast<std::size_t>(node.mesh) >= reader.model().meshes.size())
    reader.error(where, ".mesh ", node.mesh, " does not exist");
  const glm::dmat3 linear(world);
  const double columns = glm::length(linear[0]) * glm::length(linear[1]) * glm::length(linear[2]);
  if (!(std::fabs(glm::determinant(linear)) > 1e-9 * columns) || !(columns > 1e-30))
    reader.error(where, ": singular world transform (a zero or flattening scale)");
  SceneObject object;
  object.name = node.name.empty() ? where : node.name;
  object.translation = glm::dvec3(world[3]);
  object.colour = reader.baseColour(node.mesh);
  object.mesh = reader.file() + "#meshes[" + std::to_string(node.mesh) + "]";
  const bool rigid = asSimilarity(world, object);
  if (!rigid) {
    // A field is invariant only under similarities: the rest of the transform goes into this
    // node's own copy of the vertices.
    object.mesh += "@" + where;
    object.rotation = glm::dquat(1, 0, 0, 0);
    object.scale = 1.0;
  }
  for (int i = 0; i < 3; ++i)
    if (!(std::fabs(object.translation[i]) <= 1e7)) reader.error(where, ": world translation beyond 1e7");
  if (!(object.scale >= 1e-6 && object.scale <= 1e6))
    reader.error(where, ": scale ", object.scale, " outside [1e-06, 1e+06]");
  if (!meshes.count(object.mesh)) {
    Mesh mesh = reader.mesh(node.mesh);
    if (!rigid)
      for (auto& p : mesh.positions) p = linear * p;
    if (mesh.triangles.empty()) {
      logWarning(reader.file() + ": " + where + ": mesh " + std::to_string(node.mesh) + " has no triangles; left out");
      return std::nullopt;
    }
    meshes.emplace(object.mesh, std::move(mesh));
  }
  applyObjectExtras(node.extras_json_string, reader.file(), where + ".extras", object);
  return object;
}

Scene buildScene(const tinygltf::Model& model, const std::string& path) {
  const GltfReader reader(model, path);
  // glTF 2.x only: a later major version may mean anything (it was read as 2.0 silently)
  if (model.asset.version.rfind("2.", 0) != 0)
    reader.error("asset.version '", model.asset.version, "': only glTF 2.x is read");
  if (!model.asset.minVersion.empty() && model.asset.minVersion.rfind("2.", 0) != 0)
    reader.error("asset.minVersion '", model.asset.minVersion, "': only glTF 2.x is read");
  for (const auto& extension : model.extensionsRequired)
    if (extension != "KHR_mesh_quantization" && extension != "EXT_mesh_gpu_instancing" &&
        extension != "KHR_draco_mesh_compression")  // all three read
      reader.error("extensionsRequired: '", extension, "' is not supported");
  if (model.scenes.empty()) reader.error("no scene");
  const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size())
    reader.error("scene ", sceneIndex, " does not exist");
  const tinygltf::Scene& gltfScene = model.scenes[sceneIndex];

  Scene scene;
  scene.path = path;
  scene.hasGround = false;  // a glTF scene models its own ground
  auto meshes = std::make_shared<std::map<std::string, Mesh>>();
  std::vector<bool> visited(model.nodes.size(), false);
  bool haveCamera = false;
  struct Pending {
    int node;
    glm::dmat4 parent;
  };
  std::vector<Pending> stack;
  for (auto it = gltfScene.nodes.rbegin(); it != gltfScene.nodes.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0)});
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const std::string where = "nodes[" + std::to_string(pending.node) + "]";
    if (pending.node < 0 || static_cast<std::size_t>(pending.node) >= model.nodes.size())
      reader.error(where, " does not exist");
    if (visited[pending.node]) reader.error(where, " is reached twice (the node graph is not a tree)");
    visited[pending.node] = true;
    const tinygltf::Node& node = model.nodes[pending.node];
    const glm::dmat4 world = pending.parent * reader.localTransform(node, where);
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) stack.push_back({*child, world});

    if (!haveCamera) haveCamera = placeCamera(model, node, world, scene);
    if (node.mesh < 0) continue;
    const std::vector<glm::dmat4> instances = reader.gpuInstances(node, where);
    if (instances.empty()) {
      if (scene.objects.size() >= kMaxObjects) reader.error("more than ", kMaxObjects, " nodes with meshes");
      if (auto object = nodeObject(reader, node, where, world, *meshes)) scene.objects.push_back(std::move(*object));
    }
    for (std::size_t i = 0; i < instances.size(); ++i) {  // each instance an object; rigid ones share a field
      if (scene.objects.size() >= kMaxObjects) reader.error("more than ", kMaxObjects, " objects (instances included)");
      const std::string instance = where + ".EXT_mesh_gpu_instancing[" + std::to_string(i) + "]";
      if (auto object = nodeObject(reader, node, instance, world * instances[i], *meshes)) {
        object->name = (node.name.empty() ? where : node.name) + " [" + std::to_string(i) + "]";
        scene.objects.push_back(std::move(*object));
      }
    }
  }
  if (scene.objects.empty()) reader.error("no node with a triangle mesh in scene ", sceneIndex);
  if (haveCamera) {
    aimAtObjects(scene, *meshes);
  } else {
    frameObjects(scene, *meshes);
  }
  applySceneExtras(gltfScene.extras_json_string, path, "scenes[" + std::to_string(sceneIndex) + "].extras", scene);
  if (!scene.groundGiven && !anyReceiverForACaster(scene)) addGroundUnderObjects(scene, *meshes);
  scene.embeddedMeshes = std::move(meshes);
  return scene;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

bool isGltfScene(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".gltf" || ext == ".glb";
}

namespace {

// Draco primitives' indices accessors have no buffer view (the indices come out of the Draco
// buffer), which tinygltf 2.7 refuses ("accessor[N] invalid bufferView"): the JSON with those
// "indices" keys set aside, or empty when there are none.
std::string withoutDracoIndices(nlohmann::json& document) {
  if (!document.contains("meshes") || !document["meshes"].is_array()) return {};
  bool changed = false;
  for (auto& mesh : document["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (auto& primitive : mesh["primitives"])
      if (primitive.is_object() && primitive.contains("extensions") && primitive["extensions"].is_object() &&
          primitive["extensions"].contains("KHR_draco_mesh_compression") && primitive.contains("indices")) {
        primitive.erase("indices");
        changed = true;
      }
  }
  return changed ? document.dump() : std::string();
}

// The JSON read once before tinygltf sees it, for what tinygltf cannot be trusted with:
// - nesting deeper than any glTF needs: tinygltf converts JSON values (extras, extensions)
//   recursively, and 20000 nested arrays in a 40 KB file overflowed the stack (issue 15);
//   nlohmann's parser is iterative, and stops at the first container too deep;
// - what glTF forbids and tinygltf reads without a word: a node with a matrix and
//   translation, rotation or scale (it keeps the matrix), a negative mesh index (read as "no
//   mesh").
// A JSON nlohmann cannot parse is left to tinygltf's message. Returns the JSON tinygltf should
// read instead (withoutDracoIndices), or empty for the file's own.
constexpr int kMaxJsonDepth = 256;
std::string checkJson(std::string_view json, const std::string& path) {
  const nlohmann::json::parser_callback_t limitDepth = [&](int depth, nlohmann::json::parse_event_t event,
                                                           nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      fail(ErrorKind::Input, path, ": JSON nested deeper than ", kMaxJsonDepth, " levels");
    return true;
  };
  nlohmann::json document = nlohmann::json::parse(json.begin(), json.end(), limitDepth, false);
  if (!document.is_object()) return {};
  // glTF 1.0 keys its nodes, meshes and accessors by id (objects, not arrays), and may lack
  // "asset": tinygltf then says only '"asset" object not found'.
  const bool version1 =
      (document.contains("asset") && document["asset"].is_object() && document["asset"].contains("version") &&
       document["asset"]["version"].is_string() && document["asset"]["version"].get<std::string>().rfind("1.", 0) == 0) ||
      (document.contains("nodes") && document["nodes"].is_object()) ||
      (document.contains("meshes") && document["meshes"].is_object()) || document.contains("techniques");
  if (version1)
    fail(ErrorKind::Input, path, ": glTF 1.0: only glTF 2.0 is read (convert it, e.g. with gltf-pipeline)");
  if (document.contains("nodes") && document["nodes"].is_array()) {
    const nlohmann::json& nodes = document["nodes"];
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const nlohmann::json& node = nodes[i];
      if (!node.is_object()) continue;
      if (node.contains("matrix") && (node.contains("translation") || node.contains("rotation") || node.contains("scale")))
        fail(ErrorKind::Input, path, ": nodes[", i, "].matrix: given with translation, rotation or scale (glTF allows one or the other)");
      if (node.contains("mesh") && node["mesh"].is_number() && node["mesh"].get<double>() < 0)
        fail(ErrorKind::Input, path, ": nodes[", i, "].mesh ", node["mesh"].dump(), " is not an index");
    }
  }
  return withoutDracoIndices(document);
}

}  // namespace

Scene parseGltfScene(const std::string& bytes, const std::string& path) {
  std::string patched;  // the bytes with Draco primitives' indices dropped, when there are any
  if (bytes.size() > kMaxFileBytes) fail(ErrorKind::Input, path, ": larger than 1 GiB");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (binary) {
    // The container's header, before tinygltf trusts its lengths.
    std::uint32_t header[5] = {0, 0, 0, 0, 0};
    if (bytes.size() < sizeof header) fail(ErrorKind::Input, path, ": truncated GLB header");
    std::memcpy(header, bytes.data(), sizeof header);
    if (header[1] != 2) fail(ErrorKind::Input, path, ": GLB version ", header[1], " (only 2)");
    if (header[2] != bytes.size())
      fail(ErrorKind::Input, path, ": GLB length ", header[2], " but the file has ", bytes.size(), " bytes");
    if (header[3] > bytes.size() - sizeof header || header[4] != 0x4E4F534A)
      fail(ErrorKind::Input, path, ": GLB JSON chunk malformed");
    std::string json = checkJson(std::string_view(bytes).substr(sizeof header, header[3]), path);
    if (!json.empty()) {  // the same container around the new JSON chunk
      while (json.size() % 4) json += ' ';
      const std::string rest = bytes.substr(sizeof header + header[3]);
      const std::uint32_t fresh[5] = {header[0], 2u, static_cast<std::uint32_t>(sizeof header + json.size() + rest.size()),
                                      static_cast<std::uint32_t>(json.size()), header[4]};
      patched.assign(reinterpret_cast<const char*>(fresh), sizeof fresh);
      patched += json;
      patched += rest;
    }
  } else {
    patched = checkJson(bytes, path);
  }
  const std::string& input = patched.empty() ? bytes : patched;
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  loader.SetImageLoader(skipImage, nullptr);
  loader.SetFsCallbacks({boundedFileExists, unexpandedPath, readBoundedFile, refuseWrite, nullptr});
  tinygltf::Model model;
  std::string errors, warnings;
  const std::string base = std::filesystem::path(path).parent_path().string();
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &errors, &warnings,
                                              reinterpret_cast<const unsigned char*>(input.data()),
                                              static_cast<unsigned int>(input.size()), base)
                : loader.LoadASCIIFromString(&model, &errors, &warnings, input.data(),
                                             static_cast<unsigned int>(input.size()), base);
  } catch (const std::bad_alloc&) {
    fail(ErrorKind::Input, path, ": out of memory while reading (corrupt lengths?)");
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path, ": ", e.what());
  }
  if (!ok) {
    std::string first = errors.substr(0, errors.find('\n'));
    if (first.empty()) first = "not a valid glTF 2.0 file";
    fail(ErrorKind::Input, path, ": ", first);
  }
  return buildScene(model, path);
}

Scene loadGltfScene(const std::string& path) {
  std::vector<unsigned char> bytes;
  std::string error;
  if (!readBoundedFile(&bytes, &error, path, nullptr))
    fail(ErrorKind::Input, path, ": cannot read scene (",
         error.substr(error.find(": ") + 2, error.find('\n') - error.find(": ") - 2), ")");
  return parseGltfScene(std::string(bytes.begin(), bytes.end()), path);
}

}  // namespace aof
