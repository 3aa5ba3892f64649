// A content-addressed store of baked fields (docs/BATCH.md): one field file per key, the key
// a hash of everything the field depends on. Entries are written atomically, so a shared
// folder can take writers in parallel (processes, machines) and an interrupted batch keeps
// what it finished; a corrupt entry (its checksum catches it) is a miss and is rebaked.
#pragma once

#include <optional>
#include <string>

#include <aof/bake.h>
#include <aof/field.h>
#include <aof/mesh.h>
#include <aof/self_io.h>

namespace aof {

// 128 bits, hex: XXH3-128 over the mesh's content (positions and triangles), every bake
// setting, the sampler, the kernel sources and build options, the field format version and
// the device class (platform and device name: results are identical on the same kind).
std::string bakeKey(const Mesh& mesh, const BakeSettings& settings, const std::string& sampler,
                    const std::string& deviceClass);

// The same for a mesh's self-occlusion (self_occlusion.h): the mesh, its settings, the kernel
// sources and the device class; not the field's settings, which it does not depend on.
std::string selfOcclusionKey(const Mesh& mesh, const SelfOcclusionSettings& settings, const std::string& deviceClass);

class FieldCache {
 public:
  // Creates the folder if needed; throws aof::Error (Output) if it cannot.
  explicit FieldCache(std::string directory);
  // AOF_CACHE_DIR, else $XDG_CACHE_HOME/aofield, else $HOME/.cache/aofield, else .aof-cache.
  static std::string defaultDirectory();

  const std::string& directory() const { return directory_; }
  std::string path(const std::string& key) const;
  // The entry, or nothing when absent; a corrupt entry is reported, removed and a miss.
  std::optional<Field> load(const std::string& key) const;
  // The same, and an entry that is not a field of `mesh` baked with `settings` (its stored
  // mesh hash, face size, radii or sampling differ: a file copied under another key, a
  // merge of shards gone wrong) is reported, removed and a miss too.
  std::optional<Field> load(const std::string& key, const Mesh& mesh, const BakeSettings& settings) const;
  void store(const std::string& key, const Field& field) const;
  // Self-occlusion entries (KEY.aofself): an entry of another mesh is removed and a miss.
  std::optional<SelfOcclusion> loadSelf(const std::string& key, const Mesh& mesh) const;
  void storeSelf(const std::string& key, const SelfOcclusion& file) const;

 private:
  std::string directory_;
};

}  // namespace aof
