// Internal: every bake setting declared once. The command line's flags, the scene and glTF
// keys, BakeSettings::validate, the cache key (bakeKey), the field cache's check of an entry,
// the field file header's settings (at the offsets docs/FORMAT.md fixes) and the JSON reports
// are all generated from this table, so that a setting has one name and one range everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <aof/bake.h>

namespace aof {

enum class SettingKind {
  Count,      // a whole number
  Real,       // a finite number
  Triangles,  // a whole number, or "auto" (kSimplifyToResolution)
  Switch,     // on or off (true, false in JSON)
  Decimater,  // meshoptimizer or openmesh
};

struct BakeSettingInfo {
  const char* key;  // the scene and glTF key and the JSON reports' key; the flag is --key-in-kebab-case
  SettingKind kind;
  double low, high;  // the range, inclusive (lowOpen: low excluded)
  bool lowOpen;
  bool inKey;        // the field depends on it: part of the cache key (batchPoints only bounds memory)
  // Where the field file's header stores it (docs/FORMAT.md; 0: not stored): the member's own
  // type there, a switch or the decimater as a u32.
  unsigned headerOffset;
  double presets[3];  // the draft, default and high presets' values (presets.h)
  const char* help;
};

// key, BakeSettings member, kind, low, high, low open, in the cache key, header offset, the
// draft, default and high presets' values (why: docs/BENCHMARKS.md, the sweep's front), help.
// The cache key hashes the settings in this order. A switch's and the decimater's values are
// numbers here: lod 1 is on, simplifier 1 is meshoptimizer (Simplifier), simplify 0xFFFFFFFF
// is auto.
#define AOF_BAKE_SETTINGS(X)                                                                              \
  X(faceSize, faceSize, Count, 1, 256, false, true, 16, 8, 20, 24, "Stored cube-map face size")          \
  X(rFar, rFar, Real, 1.5, 1000, false, true, 60, 8, 8, 8, "Field's outer radius r_far, bounding radii") \
  X(rNear, rNear, Real, 1, 1000, false, true, 56, 6, 6, 6, "Fade start r_near, bounding radii (at most rFar)") \
  X(insideExponent, p, Real, 0, 100, true, true, 68, 2, 2, 2, "Inside-hull blend exponent p (METHOD.md)")  \
  /* default and high: a texel's own four fine texels pin its direction fit's centre, so the filter   \
   * can stay off the neighbours, whose samples tilt the fit (docs/ACCURACY.md, "The filter's          \
   * footprint") */                                                                                     \
  X(supersampling, sampling.supersampling, Count, 1, 8, false, true, 72, 1, 2, 2,                         \
    "Fine texels per stored texel, per axis")                                                             \
  X(radialSamples, sampling.radialSamples, Count, 3, 64, false, true, 76, 6, 6, 8, "Sample points per fine texel") \
  /* draft: 16 left the drafts rough (sphere roughness 0.067 against 0.033) */                          \
  X(depthCube, sampling.coverageFaceSize, Count, 4, 64, false, true, 80, 24, 64, 64,                      \
    "Depth-cube face size at each sample point")                                                          \
  X(nearest, sampling.nearestDistance, Real, 1e-4, 0.5, false, true, 84, 0.02, 0.02, 0.02,                \
    "First sample's distance outside the hull, bounding radii")                                           \
  X(filterWidth, sampling.filterWidth, Real, 0, 4, false, true, 88, 0.5, 0.26, 0.26,                      \
    "Low-pass Gaussian sigma, stored texels")                                                             \
  X(simplify, sampling.simplifyTriangles, Triangles, 0, 1e9, false, true, 112, 500, 1000, 1000,           \
    "Decimate the occluder first: to at most this many triangles (0: no), or 'auto': until the surface "  \
    "would move more than the depth cube resolves")                                                       \
  X(simplifier, sampling.simplifier, Decimater, 0, 1, false, true, 116, 1, 1, 1,                          \
    "Decimater for simplify: meshoptimizer (fast) or openmesh (OpenMesh's Decimater)")                    \
  X(lod, sampling.distanceLevels, Switch, 0, 1, false, true, 120, 1, 1, 1,                                \
    "Level of detail by distance: far sample points see the occluder simplified as far as their depth "   \
    "cubes cannot resolve (on or off)")                                                                   \
  X(batchPoints, maxBatchPoints, Count, 1024, 1e12, false, false, 0, 262144, 262144, 262144,              \
    "Sample points per batch (bounds memory)")

#define AOF_SETTING_INFO(key, member, kind, low, high, lowOpen, inKey, headerOffset, draft, normal, fine, help) \
  BakeSettingInfo{#key, SettingKind::kind, low, high, lowOpen, inKey, headerOffset, {draft, normal, fine}, help},
inline constexpr BakeSettingInfo kBakeSettings[] = {AOF_BAKE_SETTINGS(AOF_SETTING_INFO)};
#undef AOF_SETTING_INFO
inline constexpr std::size_t kBakeSettingCount = sizeof kBakeSettings / sizeof kBakeSettings[0];

// Calls visit(info, member) for every setting of `settings` (const or not), in table order,
// with the member itself (its own type: std::uint32_t, float, bool, Simplifier, ...).
template <typename Settings, typename Visit>
void forEachBakeSetting(Settings& settings, Visit&& visit) {
  std::size_t index = 0;
#define AOF_VISIT_SETTING(key, member, kind, low, high, lowOpen, inKey, headerOffset, draft, normal, fine, help) \
  visit(kBakeSettings[index++], settings.member);
  AOF_BAKE_SETTINGS(AOF_VISIT_SETTING)
#undef AOF_VISIT_SETTING
}

// "--face-size" for "faceSize".
std::string settingFlag(const BakeSettingInfo& info);

// A setting's value as a number (a switch 1 or 0, the decimater's Simplifier value) and back.
template <typename T>
double settingNumber(const T& member) {
  return static_cast<double>(member);
}
template <typename T>
void setSettingNumber(T& member, double value) {
  member = static_cast<T>(value);
}
inline void setSettingNumber(bool& member, double value) { member = value != 0.0; }
inline void setSettingNumber(Simplifier& member, double value) {
  member = static_cast<Simplifier>(static_cast<std::uint32_t>(value));
}

// A setting as the cache key hashes it and the field header stores it: its own type, a
// switch or the decimater as a u32 (no padding, no enum layout).
template <typename T>
auto storedSetting(const T& member) {
  if constexpr (std::is_same_v<T, bool> || std::is_enum_v<T>)
    return static_cast<std::uint32_t>(member);
  else
    return member;
}
// The type storedSetting gives a member of type T.
template <typename T>
using StoredSetting = decltype(storedSetting(std::declval<const T&>()));

// Every setting's value as a number, in table order.
std::vector<double> settingNumbers(const BakeSettings& settings);

// Whether `value` is one the setting takes: in range, whole for counts, "auto" or a count for
// simplify, either choice for a switch or the decimater. Empty when it is; else why not
// ("is outside [1, 256]", "is not a whole number").
std::string settingValueProblem(const BakeSettingInfo& info, double value);

// The decimater's names, by Simplifier value.
const char* decimaterName(double value);
// Simplifier value for a name; -1 when it names none.
double decimaterValue(const std::string& name);

// The settings a field records (its header: docs/FORMAT.md); batchPoints, which it does not,
// the default's. Its lod is whether levels of detail were made.
BakeSettings bakeSettingsOf(const Field& field);

// The first setting in which two settings differ, among those a field depends on (inKey);
// nullptr when they agree on all.
const char* firstDifferentSetting(const BakeSettings& a, const BakeSettings& b);

}  // namespace aof
