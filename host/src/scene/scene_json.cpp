// Scene files (docs/SCENES.md): JSON parsed with every key checked, and the keys glTF
// extras share with it (scene_options.h).
#include <aof/error.h>
#include <aof/presets.h>
#include <aof/scene.h>

#include "bake/bake_settings_table.h"
#include "mesh/simplify.h"
#include "scene/scene_options.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace aof {
namespace {

using Json = nlohmann::json;

// Reads typed values from a JSON object, naming the key path in every error.
class Reader {
 public:
  Reader(const Json& node, std::string path, std::string file)
      : node_(node), path_(std::move(path)), file_(std::move(file)) {}

  [[noreturn]] void error(const std::string& key, const std::string& what) const {
    fail(ErrorKind::Input, file_, ": ", key.empty() ? path_ : join(key), ": ", what);
  }
  bool has(const std::string& key) const { return node_.contains(key); }
  Reader child(const std::string& key) const {
    if (!node_.at(key).is_object()) error(key, "expected an object");
    return Reader(node_.at(key), join(key), file_);
  }
  double number(const std::string& key, double fallback, double low, double high) const {
    if (!has(key)) return fallback;
    const Json& value = node_.at(key);
    if (!value.is_number()) error(key, "expected a number");
    const double x = value.get<double>();
    if (!(x >= low && x <= high))
      error(key, "value " + std::to_string(x) + " outside [" + format(low) + ", " + format(high) + "]");
    return x;
  }
  // A count: a number with no fraction (faceSize 8.5 was taken as 8 without a word).
  double integer(const std::string& key, double fallback, double low, double high) const {
    const double x = number(key, fallback, low, high);
    if (x != std::floor(x)) error(key, "expected a whole number, not " + std::to_string(x));
    return x;
  }
  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!node_.at(key).is_boolean()) error(key, "expected true or false");
    return node_.at(key).get<bool>();
  }
  std::string text(const std::string& key) const {
    if (!has(key) || !node_.at(key).is_string() || node_.at(key).get<std::string>().empty())
      error(key, "expected a non-empty string");
    return node_.at(key).get<std::string>();
  }
  glm::dvec3 vector(const std::string& key, const glm::dvec3& fallback, double limit = 1e7) const {
    if (!has(key)) return fallback;
    const Json& value = node_.at(key);
    if (!value.is_array() || value.size() != 3) error(key, "expected an array of 3 numbers");
    glm::dvec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!value[i].is_number() || !std::isfinite(value[i].get<double>()) || std::fabs(value[i].get<double>()) > limit)
        error(key, "expected an array of 3 finite numbers");
      v[i] = value[i].get<double>();
    }
    return v;
  }
  glm::vec3 colour(const std::string& key, const glm::vec3& fallback) const {
    const glm::dvec3 c = vector(key, glm::dvec3(fallback), 100.0);
    if (c.x < 0 || c.y < 0 || c.z < 0) error(key, "colours are not negative");
    return glm::vec3(c);
  }
  void onlyKeys(std::initializer_list<const char*> allowed) const { onlyKeys(std::vector<const char*>(allowed)); }
  void onlyKeys(const std::vector<const char*>& allowed) const {
    for (const auto& item : node_.items()) {
      bool known = false;
      for (const char* key : allowed) known = known || item.key() == key;
      if (!known) error(item.key(), "unknown key");
    }
  }
  const Json& node() const { return node_; }
  const std::string& path() const { return path_; }

  static std::string format(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const Json& node_;
  std::string path_, file_;
};

// A `bake` object: a preset, then any setting of the table (bake_settings_table.h) by its key.
BakeSettings readBakeSettings(const Reader& r) {
  std::vector<const char*> keys{"preset"};
  for (const BakeSettingInfo& info : kBakeSettings) keys.push_back(info.key);
  r.onlyKeys(keys);
  BakeSettings s;
  if (r.has("preset")) {
    const std::string name = r.text("preset");
    const auto& names = bakePresetNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
      r.error("preset", "unknown preset '" + name + "' (draft, default or high)");
    s = bakePreset(name);
  }
  const bool rNearGiven = r.has("rNear");
  forEachBakeSetting(s, [&](const BakeSettingInfo& info, auto& member) {
    if (!r.has(info.key)) return;
    const Json& value = r.node()[info.key];
    double number = 0.0;
    switch (info.kind) {
      case SettingKind::Switch:
        number = r.boolean(info.key, false) ? 1.0 : 0.0;
        break;
      case SettingKind::Decimater:
        number = decimaterValue(r.text(info.key));
        if (number < 0) r.error(info.key, "expected \"meshoptimizer\" or \"openmesh\"");
        break;
      case SettingKind::Triangles:
        if (value.is_string()) {
          if (value.get<std::string>() != "auto") r.error(info.key, "expected a triangle count or \"auto\"");
          number = kSimplifyToResolution;
          break;
        }
        [[fallthrough]];
      default:
        if (!value.is_number()) r.error(info.key, "expected a number");
        number = value.get<double>();
        if (const std::string problem = settingValueProblem(info, number); !problem.empty())
          r.error(info.key, "value " + Reader::format(number) + " " + problem);
    }
    setSettingNumber(member, number);
  });
  // An r_far below the preset's r_near takes r_near along (to 3/4 of it) unless both are given.
  if (!rNearGiven) s.rNear = std::min(s.rNear, 0.75f * s.rFar);
  if (s.rNear > s.rFar) r.error("rNear", "value " + Reader::format(s.rNear) + " is beyond rFar " + Reader::format(s.rFar));
  return s;
}

std::string resolvePath(const std::string& base, const std::string& path) {
  if (isBuiltinMesh(path) || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base).parent_path() / path).lexically_normal().string();
}

// The keys a scene object shares with a glTF node's `extras.aof`.
void readObjectOptions(const Reader& r, const std::string& scenePath, SceneObject& o) {
  o.casts = r.boolean("casts", o.casts);
  o.receives = r.boolean("receives", o.receives);
  o.colour = r.colour("colour", o.colour);
  if (r.has("field")) o.fieldPath = resolvePath(scenePath, r.text("field"));
  if (r.has("bake")) o.bake = readBakeSettings(r.child("bake"));
}

SceneObject readObject(const Reader& r, const std::string& scenePath) {
  r.onlyKeys(
      {"name", "mesh", "translation", "rotation", "scale", "casts", "receives", "colour", "field", "bake", "restOn"});
  SceneObject o;
  o.name = r.has("name") ? r.text("name") : r.path();
  o.mesh = resolvePath(scenePath, r.text("mesh"));
  o.translation = r.vector("translation", o.translation);
  if (r.has("rotation")) {
    const Reader rotation = r.child("rotation");
    rotation.onlyKeys({"axis", "degrees"});
    const glm::dvec3 axis = rotation.vector("axis", {0, 1, 0});
    if (!(glm::length(axis) > 1e-9)) rotation.error("axis", "zero-length axis");
    o.rotation = glm::angleAxis(glm::radians(rotation.number("degrees", 0, -36000, 36000)), glm::normalize(axis));
  }
  o.scale = r.number("scale", 1.0, 1e-6, 1e6);
  if (!(o.scale > 0)) r.error("scale", "expected a number > 0");
  readObjectOptions(r, scenePath, o);
  if (r.has("restOn")) o.restOn = r.text("restOn");
  return o;
}

// The keys a scene file shares with a glTF scene's `extras.aof`: all but `objects`.
void readSceneOptions(const Reader& r, Scene& scene) {
  if (r.has("image")) {
    const Reader image = r.child("image");
    image.onlyKeys({"width", "height"});
    scene.width = static_cast<int>(image.integer("width", scene.width, 1, kMaxImageSide));
    scene.height = static_cast<int>(image.integer("height", scene.height, 1, kMaxImageSide));
    if (static_cast<long long>(scene.width) * scene.height > kMaxImagePixels)
      image.error("width", std::to_string(scene.width) + " x " + std::to_string(scene.height) +
                               " pixels is more than a render holds (4096 x 4096 in all)");
  }
  if (r.has("camera")) {
    const Reader camera = r.child("camera");
    camera.onlyKeys({"eye", "target", "up", "fovY"});
    scene.eye = camera.vector("eye", scene.eye);
    scene.target = camera.vector("target", scene.target);
    scene.up = camera.vector("up", scene.up);
    scene.fovYDegrees = camera.number("fovY", scene.fovYDegrees, 1, 170);
    if (!(glm::length(scene.eye - scene.target) > 0)) camera.error("target", "equals the eye");
    if (!(glm::length(glm::cross(scene.eye - scene.target, scene.up)) > 1e-9))
      camera.error("up", "parallel to the view direction");
  }
  scene.ambient = r.colour("ambient", scene.ambient);
  scene.background = r.colour("background", scene.background);
  if (r.has("light")) {
    const Reader light = r.child("light");
    light.onlyKeys({"direction", "colour"});
    const glm::dvec3 direction = light.vector("direction", {0, -1, 0});
    if (!(glm::length(direction) > 1e-9)) light.error("direction", "zero-length direction");
    scene.lightDirection = glm::vec3(-glm::normalize(direction));
    scene.lightColour = light.colour("colour", {1, 1, 1});
  }
  scene.selfOcclusion = r.boolean("selfOcclusion", scene.selfOcclusion);
  if (r.has("ground")) {
    scene.groundGiven = true;
    if (r.node()["ground"].is_boolean()) {
      scene.hasGround = r.node()["ground"].get<bool>();
    } else {
      const Reader ground = r.child("ground");
      ground.onlyKeys({"height", "size", "colour"});
      scene.hasGround = true;  // a ground given as an object is wanted (glTF scenes start without)
      scene.groundHeight = ground.number("height", 0, -1e7, 1e7);
      scene.groundSize = ground.number("size", scene.groundSize, 1e-6, 1e7);
      scene.groundColour = ground.colour("colour", scene.groundColour);
    }
  }
}

// The `aof` member of a glTF extras object (raw JSON text), if there is one.
std::optional<Json> aofExtras(const std::string& extrasJson, const std::string& file, const std::string& key) {
  if (extrasJson.empty()) return std::nullopt;
  Json extras;
  try {
    extras = Json::parse(extrasJson);
  } catch (const Json::exception& e) {
    fail(ErrorKind::Input, file, ": ", key, ": not valid JSON (", e.what(), ")");
  }
  if (!extras.is_object() || !extras.contains("aof")) return std::nullopt;
  if (!extras["aof"].is_object()) fail(ErrorKind::Input, file, ": ", key, ".aof: expected an object");
  return extras["aof"];
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& path) {
  Json root;
  // A key given twice in one object: nlohmann keeps the last without a word (issue 15).
  std::vector<std::set<std::string>> keys;  // per open object
  std::string duplicate;
  const Json::parser_callback_t noDuplicates = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == Json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
        duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  try {
    root = Json::parse(text, noDuplicates);
  } catch (const Json::parse_error& e) {
    fail(ErrorKind::Input, path, ": not valid JSON (byte ", e.byte, ")");
  } catch (const Json::exception& e) {  // e.g. a number beyond double's range (found by fuzzing)
    fail(ErrorKind::Input, path, ": not valid JSON (", e.what(), ")");
  }
  if (!duplicate.empty()) fail(ErrorKind::Input, path, ": key '", duplicate, "' given twice in one object");
  if (!root.is_object()) fail(ErrorKind::Input, path, ": expected a JSON object");
  const Reader r(root, "", path);
  r.onlyKeys({"image", "camera", "ambient", "light", "background", "ground", "selfOcclusion", "objects"});
  Scene scene;
  scene.path = path;
  readSceneOptions(r, scene);
  if (!r.has("objects") || !root["objects"].is_array() || root["objects"].empty())
    r.error("objects", "expected a non-empty array of objects");
  if (root["objects"].size() > 4096) r.error("objects", "more than 4096 objects");
  for (std::size_t i = 0; i < root["objects"].size(); ++i) {
    const std::string key = "objects[" + std::to_string(i) + "]";
    if (!root["objects"][i].is_object()) r.error(key, "expected an object");
    scene.objects.push_back(readObject(Reader(root["objects"][i], key, path), path));
    const std::string& support = scene.objects.back().restOn;
    bool known = support.empty() || support == "ground";
    for (std::size_t j = 0; j + 1 < scene.objects.size(); ++j) known = known || scene.objects[j].name == support;
    if (!known) r.error(key + ".restOn", "'" + support + "' is neither \"ground\" nor the name of an earlier object");
  }
  return scene;
}

void applySceneExtras(const std::string& extrasJson, const std::string& file, const std::string& key, Scene& scene) {
  const std::optional<Json> options = aofExtras(extrasJson, file, key);
  if (!options) return;
  const Reader r(*options, key + ".aof", file);
  r.onlyKeys({"image", "camera", "ambient", "light", "background", "ground", "selfOcclusion"});
  readSceneOptions(r, scene);
}

void applyObjectExtras(const std::string& extrasJson, const std::string& file, const std::string& key,
                       SceneObject& object) {
  const std::optional<Json> options = aofExtras(extrasJson, file, key);
  if (!options) return;
  const Reader r(*options, key + ".aof", file);
  r.onlyKeys({"casts", "receives", "colour", "field", "bake"});
  readObjectOptions(r, file, object);
}

Scene loadScene(const std::string& path) {
  if (isGltfScene(path)) return loadGltfScene(path);
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) fail(ErrorKind::Input, path, ": cannot read scene (", error.message(), ")");
  if (size > (64u << 20)) fail(ErrorKind::Input, path, ": scene file larger than 64 MB");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path);
}

}  // namespace aof
