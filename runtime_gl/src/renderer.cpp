#include <epoxy/gl.h>

#include <aof/error.h>
#include <aof/field_io.h>
#include <aof/prepared_scene.h>
#include "util/kernel_math.h"
#include "mesh/shading_vertices.h"
#include <aof_gl/headless_context.h>
#include <aof_gl/renderer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace aof::detail {
extern const char* const kRuntimeHeaderSource;
extern const char* const kGbufferEncodingSource;
extern const char* const kGbufferVertSource;
extern const char* const kGbufferFragSource;
extern const char* const kFieldVertSource;
extern const char* const kFieldFragSource;
extern const char* const kScreenVertSource;
extern const char* const kShadeFragSource;
}  // namespace aof::detail

namespace aof::gl {
namespace {

// Binds aof_runtime.h to GLSL 4.50 (see its header comment).
constexpr const char* kPrelude =
    "#version 450 core\n"
    "#define aof_real float\n#define AOF_FN\n#define AOF_R(x) float(x)\n#define fabs abs\n#define fmax max\n#define atan2 atan\n";
constexpr const char* kLookupPrelude = "#define AOF_ACAP aofAcapLookup\nfloat aofAcapLookup(float Omega, float cb);\n";
constexpr int kAcapTableSize = 256;  // per axis; exact at texel centres, edges included

GLuint compileShader(GLenum type, const std::vector<const char*>& sources, const char* what) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, static_cast<GLsizei>(sources.size()), sources.data(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    std::string first = log;
    first = first.substr(0, first.find('\n'));
    fail(ErrorKind::Device, "GLSL ", what, " failed to compile: ", first);
  }
  return shader;
}

GLuint linkProgram(const std::vector<const char*>& vertex, const std::vector<const char*>& fragment, const char* what) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex, what),
               fs = compileShader(GL_FRAGMENT_SHADER, fragment, what);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    fail(ErrorKind::Device, "GLSL ", what,
         " failed to link: ", std::string(log).substr(0, std::string(log).find('\n')));
  }
  return program;
}

GLint location(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

// Per triangle corner: position, the renderer's shading normal (shading_vertices.h) and the
// shading vertex's self-occlusion A on its front and back (0 without; a closed mesh's back
// is never seen, its front's value stands in).
constexpr int kVertexFloats = 8;
std::vector<float> interleavedVertices(const Mesh& mesh, const SelfOcclusion* self) {
  const ShadingVertices shading = shadingVertices(mesh);
  AOF_CHECK(!self || self->occlusion.size() == shading.positions.size());
  std::vector<float> out;
  out.reserve(mesh.triangles.size() * 3 * kVertexFloats);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = shading.cornerVertex[3 * f + k];
      const glm::dvec3& p = mesh.positions[mesh.triangles[f][k]];
      const glm::dvec3& n = shading.normals[v];
      const float front = self ? self->occlusion[v] : 0.0f;
      const float back = self && !self->backOcclusion.empty() ? self->backOcclusion[v] : front;
      out.insert(out.end(), {float(p.x), float(p.y), float(p.z), float(n.x), float(n.y), float(n.z), front, back});
    }
  return out;
}

struct Geometry {
  GLuint vao = 0, vbo = 0;
  GLsizei vertices = 0;
};

Geometry uploadGeometry(const std::vector<float>& interleaved) {
  Geometry g;
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
               GL_STATIC_DRAW);
  const GLsizei stride = kVertexFloats * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  g.vertices = static_cast<GLsizei>(interleaved.size() / kVertexFloats);
  return g;
}

// Texel values of a field as a cube map, `channels` (3: RGB, 4: RGBA) per texel in the
// file's texel order (docs/FORMAT.md), which is GL's.
GLuint cubeTexture(const Field& field, const std::vector<float>& data, int channels, bool half) {
  GLuint texture;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_CUBE_MAP, texture);
  const bool rgba = channels == 4;
  const GLint internal = rgba ? (half ? GL_RGBA16F : GL_RGBA32F) : (half ? GL_RGB16F : GL_RGB32F);
  const std::size_t faceValues = static_cast<std::size_t>(field.faceSize) * field.faceSize * channels;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (int face = 0; face < 6; ++face)  // the file's texel order is GL's (docs/FORMAT.md)
    glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, 0, internal, static_cast<GLsizei>(field.faceSize),
                 static_cast<GLsizei>(field.faceSize), 0, rgba ? GL_RGBA : GL_RGB, GL_FLOAT, &data[face * faceValues]);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

GLuint acapTableTexture() {
  std::vector<float> table(kAcapTableSize * kAcapTableSize);
  for (int j = 0; j < kAcapTableSize; ++j) {
    const double cb = -1.0 + 2.0 * j / (kAcapTableSize - 1);
    for (int i = 0; i < kAcapTableSize; ++i)
      table[j * kAcapTableSize + i] =
          static_cast<float>(mathd::aofAcap(2.0 * 3.141592653589793 * i / (kAcapTableSize - 1), cb));
  }
  GLuint texture;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, kAcapTableSize, kAcapTableSize, 0, GL_RED, GL_FLOAT, table.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

GLuint renderTarget(GLenum internal, int width, int height) {
  GLuint texture;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal, width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return texture;
}

glm::mat4 toFloat(const glm::dmat4& m) { return glm::mat4(m); }

}  // namespace

struct SceneRenderer::Impl {
  const PreparedScene& scene;
  std::unique_ptr<HeadlessContext> context;
  GLuint gbufferProgram = 0, fieldProgram = 0, fieldLookupProgram = 0, shadeProgram = 0;
  std::vector<Geometry> objects;
  Geometry ground, cube;
  GLuint emptyVao = 0, acapTable = 0;
  std::map<bool, std::vector<std::array<GLuint, 4>>> fieldTextures;  // by half-float flag, per object
  GLuint gbufferFbo = 0, visibilityFbo = 0, colourFbo = 0;
  GLuint positionTexture = 0, normalTexture = 0, albedoTexture = 0, depthTexture = 0, visibilityTexture = 0,
         colourTexture = 0, selfTexture = 0;
  GLuint timers[2] = {0, 0};
  glm::dvec3 origin{0.0};                  // render space = world - origin
  std::vector<glm::dvec3> meshCentres;     // vertex buffers hold positions relative to these

  explicit Impl(const PreparedScene& s) : scene(s), origin(s.scene.target) {
    context = HeadlessContext::create();
    using namespace aof::detail;
    gbufferProgram =
        linkProgram({kPrelude, kGbufferVertSource}, {kPrelude, kGbufferEncodingSource, kGbufferFragSource}, "G-buffer shader");
    fieldProgram =
        linkProgram({kPrelude, kFieldVertSource}, {kPrelude, kGbufferEncodingSource, kRuntimeHeaderSource, kFieldFragSource},
                    "field shader");
    fieldLookupProgram =
        linkProgram({kPrelude, kFieldVertSource},
                    {kPrelude, kGbufferEncodingSource, kLookupPrelude, kRuntimeHeaderSource, kFieldFragSource},
                    "field shader (LUT)");
    shadeProgram =
        linkProgram({kPrelude, kScreenVertSource}, {kPrelude, kGbufferEncodingSource, kShadeFragSource}, "shading shader");
    // Instances of one mesh (with one self-occlusion) share their vertex buffer.
    std::map<std::pair<std::uint64_t, const SelfOcclusion*>, std::size_t> uploaded;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
      const Mesh& mesh = scene.meshes[i];
      const SelfOcclusion* self = i < scene.selfOcclusion.size() ? scene.selfOcclusion[i].get() : nullptr;
      const auto [at, fresh] = uploaded.emplace(std::make_pair(scene.meshes.hash(i), self), i);
      if (!fresh) {
        meshCentres.push_back(meshCentres[at->second]);
        objects.push_back(objects[at->second]);
        continue;
      }
      // Relative to the bounding box's centre: a mesh far from its own origin keeps its detail.
      const glm::dvec3 centre = mesh.positions.empty() ? glm::dvec3(0.0) : meshBounds(mesh).centre();
      Mesh local = mesh;
      for (auto& p : local.positions) p -= centre;
      meshCentres.push_back(centre);
      objects.push_back(uploadGeometry(interleavedVertices(local, self)));
    }
    const float h = static_cast<float>(0.5 * scene.scene.groundSize), y = 0.0f;  // at groundHeight by its matrix
    ground = uploadGeometry({-h, y, -h, 0, 1, 0, 0, 0, -h, y, h, 0, 1, 0, 0, 0, h, y, h,  0, 1, 0, 0, 0,
                             -h, y, -h, 0, 1, 0, 0, 0, h,  y, h, 0, 1, 0, 0, 0, h, y, -h, 0, 1, 0, 0, 0});
    std::vector<float> cubeVertices;
    const Mesh box = makeBuiltinMesh("builtin:box:x=2,y=2,z=2");
    for (const auto& t : box.triangles)
      for (auto v : t)
        cubeVertices.insert(cubeVertices.end(), {float(box.positions[v].x), float(box.positions[v].y),
                                                 float(box.positions[v].z), 0, 0, 0, 0, 0});
    cube = uploadGeometry(cubeVertices);
    glGenVertexArrays(1, &emptyVao);
    acapTable = acapTableTexture();
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    createTargets(scene.scene.width, scene.scene.height);
    glGenQueries(2, timers);
  }

  void createTargets(int width, int height) {
    positionTexture = renderTarget(GL_RGBA32F, width, height);
    normalTexture = renderTarget(GL_RGBA32F, width, height);
    albedoTexture = renderTarget(GL_RGBA8, width, height);
    depthTexture = renderTarget(GL_DEPTH_COMPONENT32F, width, height);
    visibilityTexture = renderTarget(GL_R32F, width, height);
    selfTexture = renderTarget(GL_R32F, width, height);
    colourTexture = renderTarget(GL_RGBA8, width, height);
    glGenFramebuffers(1, &gbufferFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, gbufferFbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, positionTexture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, normalTexture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2, GL_TEXTURE_2D, albedoTexture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT3, GL_TEXTURE_2D, selfTexture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depthTexture, 0);
    const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
    glDrawBuffers(4, buffers);
    checkFramebuffer("G-buffer");
    glGenFramebuffers(1, &visibilityFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, visibilityFbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, visibilityTexture, 0);
    checkFramebuffer("visibility buffer");
    glGenFramebuffers(1, &colourFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, colourFbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colourTexture, 0);
    checkFramebuffer("colour buffer");
  }

  static void checkFramebuffer(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      fail(ErrorKind::Device, "OpenGL ", what, " incomplete (status 0x", std::hex, status, ")");
  }

  const std::vector<std::array<GLuint, 4>>& textures(bool half) {
    auto& list = fieldTextures[half];
    if (list.empty()) {
      // Instances share their field's evaluator: one set of textures for all of them.
      std::map<const FieldEvaluator*, std::size_t> uploaded;
      for (const auto& field : scene.fields) {
        if (field && uploaded.count(field.get())) {
          list.push_back(list[uploaded[field.get()]]);
        } else if (field) {
          uploaded.emplace(field.get(), list.size());
          const Field& f = field->field();
          // Payload planes 1 and 4 in one RGBA map (C0, e), planes 2 and 3 in another (C1, d),
          // plane 5 (C2) in a third.
          std::vector<float> C0e, C1d;
          C0e.reserve(4 * f.e.size());
          C1d.reserve(4 * f.d.size());
          for (std::size_t t = 0; t < f.d.size(); ++t) {
            C0e.insert(C0e.end(), {f.C0[3 * t], f.C0[3 * t + 1], f.C0[3 * t + 2], f.e[t]});
            C1d.insert(C1d.end(), {f.C1[3 * t], f.C1[3 * t + 1], f.C1[3 * t + 2], f.d[t]});
          }
          list.push_back(
              {cubeTexture(f, f.abcr0, 4, half), cubeTexture(f, C0e, 4, half), cubeTexture(f, C1d, 4, half),
               cubeTexture(f, f.C2, 3, half)});
        } else {
          list.push_back({0, 0, 0, 0});
        }
      }
    }
    return list;
  }

  glm::dmat4 worldToClip() const {
    const Scene& s = scene.scene;
    const double distance = glm::length(s.eye - s.target);
    const glm::dmat4 view = glm::lookAt(s.eye - origin, s.target - origin, s.up);
    const double near = s.clipNear > 0.0 ? s.clipNear : 1e-3 * distance;
    const double far = s.clipFar > near ? s.clipFar : std::max(1e3 * distance, 1e3 * near);
    const glm::dmat4 projection = glm::perspective(glm::radians(s.fovYDegrees), double(s.width) / s.height, near, far);
    return projection * view;
  }

  static glm::dmat4 modelToWorld(const SceneObject& o) {
    return glm::translate(glm::dmat4(1.0), o.translation) * glm::mat4_cast(o.rotation) *
           glm::scale(glm::dmat4(1.0), glm::dvec3(o.scale));
  }
  glm::dmat4 worldToRender() const { return glm::translate(glm::dmat4(1.0), -origin); }

  void gbufferPass(const glm::dmat4& clip) {
    glBindFramebuffer(GL_FRAMEBUFFER, gbufferFbo);
    glViewport(0, 0, scene.scene.width, scene.scene.height);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    const float zero[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, zero);
    glClearBufferfv(GL_COLOR, 2, zero);
    glClearBufferfv(GL_COLOR, 3, zero);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(gbufferProgram);
    glUniformMatrix4fv(location(gbufferProgram, "worldToClip"), 1, GL_FALSE, glm::value_ptr(toFloat(clip)));
    auto draw = [&](const Geometry& g, const glm::dmat4& model, const glm::dmat3& normal, float id, bool receives,
                    glm::vec3 albedo) {
      glUniformMatrix4fv(location(gbufferProgram, "modelToWorld"), 1, GL_FALSE, glm::value_ptr(toFloat(model)));
      glUniformMatrix3fv(location(gbufferProgram, "normalToWorld"), 1, GL_FALSE, glm::value_ptr(glm::mat3(normal)));
      glUniform1f(location(gbufferProgram, "receiverId"), id);
      glUniform1f(location(gbufferProgram, "receivesFlag"),
                  float(receives ? AOF_GBUFFER_RECEIVER : AOF_GBUFFER_NON_RECEIVER));
      glUniform3fv(location(gbufferProgram, "albedo"), 1, glm::value_ptr(albedo));
      glBindVertexArray(g.vao);
      glDrawArrays(GL_TRIANGLES, 0, g.vertices);
    };
    if (scene.scene.hasGround)
      draw(ground, worldToRender() * glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, scene.scene.groundHeight, 0.0)),
           glm::dmat3(1.0), float(AOF_GBUFFER_GROUND), true, scene.scene.groundColour);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const SceneObject& o = scene.scene.objects[i];
      const glm::dmat4 model = worldToRender() * modelToWorld(o) * glm::translate(glm::dmat4(1.0), meshCentres[i]);
      draw(objects[i], model, glm::mat3_cast(o.rotation), gbufferObjectId(i), o.receives, o.colour);
    }
  }

  void fieldPass(const glm::dmat4& clip, const RenderOptions& options) {
    glBindFramebuffer(GL_FRAMEBUFFER, visibilityFbo);
    const float one[4] = {1, 1, 1, 1};
    glClearBufferfv(GL_COLOR, 0, one);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);  // back faces: each pixel once, even with the camera inside the volume
    glEnable(GL_BLEND);
    glBlendFunc(GL_ZERO, GL_SRC_COLOR);  // visibility *= 1 - A_k
    const GLuint program = options.capIntegral == CapIntegral::LookupTable ? fieldLookupProgram : fieldProgram;
    glUseProgram(program);
    glUniform1i(location(program, "gPosition"), 0);
    glUniform1i(location(program, "gNormal"), 1);
    glUniform1i(location(program, "abcr0Map"), 2);
    glUniform1i(location(program, "c0eMap"), 3);
    glUniform1i(location(program, "acapTable"), 4);
    glUniform1i(location(program, "c1dMap"), 5);
    glUniform1i(location(program, "c2Map"), 6);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, positionTexture);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, normalTexture);
    glActiveTexture(GL_TEXTURE4);
    glBindTexture(GL_TEXTURE_2D, acapTable);
    const auto& maps = textures(options.halfFloatFields);
    glBindVertexArray(cube.vao);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!scene.fields[i]) continue;
      const SceneObject& o = scene.scene.objects[i];
      const Field& field = scene.fields[i]->field();
      // Render space -> world -> mesh -> field frame (bounding radii around o), in double.
      const glm::dmat4 worldToMesh = glm::inverse(modelToWorld(o)) * glm::inverse(worldToRender());
      const glm::dmat4 meshToField = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0 / field.boundingRadius)) *
                                     glm::translate(glm::dmat4(1.0), -field.centre);
      const double half = field.rFar * field.boundingRadius * o.scale;
      const glm::dmat4 proxy =
          glm::translate(glm::dmat4(1.0), o.toWorld(field.centre) - origin) * glm::scale(glm::dmat4(1.0), glm::dvec3(half));
      glUniformMatrix4fv(location(program, "proxyToClip"), 1, GL_FALSE, glm::value_ptr(toFloat(clip * proxy)));
      glUniformMatrix4fv(location(program, "worldToField"), 1, GL_FALSE,
                         glm::value_ptr(toFloat(meshToField * worldToMesh)));
      glUniformMatrix3fv(location(program, "normalToField"), 1, GL_FALSE,
                         glm::value_ptr(glm::mat3(glm::mat3_cast(glm::inverse(o.rotation)))));
      glUniform1f(location(program, "occluderId"), gbufferObjectId(i));
      glUniform1f(location(program, "A0"), field.A0);
      glUniform1f(location(program, "insideExponent"), field.p);
      glUniform1f(location(program, "centreDriftScale"), field.centreDriftScale);
      glUniform1f(location(program, "omegaNearScale"), field.omegaNearScale);
      glUniform1f(location(program, "rNear"), field.rNear);
      glUniform1f(location(program, "rFar"), field.rFar);
      glUniform3fv(location(program, "sheetNormal"), 1, glm::value_ptr(field.sheetNormal));
      glUniform1i(location(program, "layerCount"), static_cast<GLint>(field.layers.size()));
      if (!field.layers.empty()) {
        std::vector<glm::vec4> layerEdges(field.layers.size() * kMaxFieldLayerEdges, glm::vec4(0.0f));
        GLint edgeCounts[kMaxFieldLayers] = {}, layers = static_cast<GLint>(field.layers.size());
        GLfloat offsets[kMaxFieldLayers] = {}, thicknesses[kMaxFieldLayers] = {};
        for (std::size_t l = 0; l < field.layers.size(); ++l) {
          std::copy(field.layers[l].edges.begin(), field.layers[l].edges.end(), layerEdges.begin() + l * kMaxFieldLayerEdges);
          edgeCounts[l] = static_cast<GLint>(field.layers[l].edges.size());
          offsets[l] = field.layers[l].offset;
          thicknesses[l] = field.layers[l].halfThickness;
        }
        glUniform4fv(location(program, "sheetEdges"), static_cast<GLsizei>(layerEdges.size()), glm::value_ptr(layerEdges.front()));
        glUniform1iv(location(program, "layerEdgeCount"), layers, edgeCounts);
        glUniform1fv(location(program, "layerOffset"), layers, offsets);
        glUniform1fv(location(program, "layerHalfThickness"), layers, thicknesses);
        glUniform3fv(location(program, "layerNormal"), 1, glm::value_ptr(field.layerNormal));
      }
      const std::vector<glm::vec4>& edges = scene.fields[i]->sheetEdges();
      glUniform1i(location(program, "sheetEdgeCount"), static_cast<GLint>(edges.size()));
      if (!edges.empty()) {
        glUniform4fv(location(program, "sheetEdges"), static_cast<GLsizei>(edges.size()), glm::value_ptr(edges.front()));
        glUniform1f(location(program, "sheetHalfThickness"), scene.fields[i]->sheetHalfThickness());
      }
      glUniform3fv(location(program, "sheetU"), 1, glm::value_ptr(scene.fields[i]->sheetU()));  // 0 but for (layered) sheets
      glUniform3fv(location(program, "sheetV"), 1, glm::value_ptr(scene.fields[i]->sheetV()));
      glActiveTexture(GL_TEXTURE2);
      glBindTexture(GL_TEXTURE_CUBE_MAP, maps[i][0]);
      glActiveTexture(GL_TEXTURE3);
      glBindTexture(GL_TEXTURE_CUBE_MAP, maps[i][1]);
      glActiveTexture(GL_TEXTURE5);
      glBindTexture(GL_TEXTURE_CUBE_MAP, maps[i][2]);
      glActiveTexture(GL_TEXTURE6);
      glBindTexture(GL_TEXTURE_CUBE_MAP, maps[i][3]);
      glDrawArrays(GL_TRIANGLES, 0, cube.vertices);
    }
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
  }

  // withSelf: the visibility buffer holds the fields' product only, and each vertex's
  // self-occlusion multiplies it; without, it is the complete visibility (a reference's).
  void shadePass(bool withSelf) {
    glBindFramebuffer(GL_FRAMEBUFFER, colourFbo);
    glUseProgram(shadeProgram);
    const char* samplers[] = {"gPosition", "gNormal", "gAlbedo", "visibilityBuffer", "selfBuffer"};
    const GLuint inputs[] = {positionTexture, normalTexture, albedoTexture, visibilityTexture, selfTexture};
    glUniform1f(location(shadeProgram, "selfWeight"), withSelf ? 1.0f : 0.0f);
    for (int k = 0; k < 5; ++k) {
      glUniform1i(location(shadeProgram, samplers[k]), k);
      glActiveTexture(GL_TEXTURE0 + k);
      glBindTexture(GL_TEXTURE_2D, inputs[k]);
    }
    const Scene& s = scene.scene;
    glUniform3fv(location(shadeProgram, "ambient"), 1, glm::value_ptr(s.ambient));
    const glm::vec3 lightDirection = s.lightDirection.value_or(glm::vec3(0, 1, 0));
    glUniform3fv(location(shadeProgram, "lightDirection"), 1, glm::value_ptr(lightDirection));
    const glm::vec3 lightColour = s.lightDirection ? s.lightColour : glm::vec3(0.0f);
    glUniform3fv(location(shadeProgram, "lightColour"), 1, glm::value_ptr(lightColour));
    glUniform3fv(location(shadeProgram, "background"), 1, glm::value_ptr(s.background));
    glBindVertexArray(emptyVao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  template <typename T>
  std::vector<T> readBack(GLuint fbo, GLenum attachment, GLenum format, GLenum type, int channels) {
    const int w = scene.scene.width, h = scene.scene.height;
    std::vector<T> pixels(static_cast<std::size_t>(w) * h * channels), flipped(pixels.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, format, type, pixels.data());
    const std::size_t row = static_cast<std::size_t>(w) * channels;
    for (int y = 0; y < h; ++y) std::copy_n(&pixels[(h - 1 - y) * row], row, &flipped[y * row]);  // top row first
    return flipped;
  }
};

SceneRenderer::SceneRenderer(const PreparedScene& scene) : impl_(std::make_unique<Impl>(scene)) {}
SceneRenderer::~SceneRenderer() = default;

RenderOutput SceneRenderer::render(const RenderOptions& options) {
  Impl& r = *impl_;
  RenderOutput out;
  out.width = r.scene.scene.width;
  out.height = r.scene.scene.height;
  out.renderer = r.context->renderer();
  out.version = r.context->version();
  out.platform = r.context->platform();
  out.origin = r.origin;
  const glm::dmat4 clip = r.worldToClip();
  for (int frame = 0; frame < std::max(1, options.frames); ++frame) {
    glBeginQuery(GL_TIME_ELAPSED, r.timers[0]);
    r.gbufferPass(clip);
    glEndQuery(GL_TIME_ELAPSED);
    glBeginQuery(GL_TIME_ELAPSED, r.timers[1]);
    r.fieldPass(clip, options);
    glEndQuery(GL_TIME_ELAPSED);
    r.shadePass(true);
    GLuint64 nanoseconds[2] = {0, 0};
    for (int k = 0; k < 2; ++k) glGetQueryObjectui64v(r.timers[k], GL_QUERY_RESULT, &nanoseconds[k]);
    out.gbufferMs.push_back(nanoseconds[0] * 1e-6);
    out.fieldMs.push_back(nanoseconds[1] * 1e-6);
  }
  out.rgba = r.readBack<std::uint8_t>(r.colourFbo, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_UNSIGNED_BYTE, 4);
  out.position = r.readBack<float>(r.gbufferFbo, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_FLOAT, 4);
  out.normal = r.readBack<float>(r.gbufferFbo, GL_COLOR_ATTACHMENT1, GL_RGBA, GL_FLOAT, 4);
  const auto visibility = r.readBack<float>(r.visibilityFbo, GL_COLOR_ATTACHMENT0, GL_RED, GL_FLOAT, 1);
  out.selfOcclusion = r.readBack<float>(r.gbufferFbo, GL_COLOR_ATTACHMENT3, GL_RED, GL_FLOAT, 1);
  out.occlusion.resize(visibility.size());
  for (std::size_t i = 0; i < visibility.size(); ++i)
    out.occlusion[i] = out.shows(i) ? 1.0f - visibility[i] : 0.0f;
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) fail(ErrorKind::Device, "OpenGL error 0x", std::hex, error, " while rendering");
  return out;
}

std::vector<std::uint8_t> SceneRenderer::shadeWithOcclusion(const std::vector<float>& occlusion) {
  Impl& r = *impl_;
  const int w = r.scene.scene.width, h = r.scene.scene.height;
  AOF_CHECK(occlusion.size() == static_cast<std::size_t>(w) * h);
  std::vector<float> visibility(occlusion.size());
  for (int y = 0; y < h; ++y)  // to GL's bottom-first rows
    for (int x = 0; x < w; ++x)
      visibility[static_cast<std::size_t>(h - 1 - y) * w + x] = 1.0f - occlusion[static_cast<std::size_t>(y) * w + x];
  glBindTexture(GL_TEXTURE_2D, r.visibilityTexture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, visibility.data());
  r.shadePass(false);
  return r.readBack<std::uint8_t>(r.colourFbo, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_UNSIGNED_BYTE, 4);
}

}  // namespace aof::gl
