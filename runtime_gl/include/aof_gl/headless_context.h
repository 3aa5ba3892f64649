// A headless OpenGL 4.5 core context through EGL: EGL_EXT_platform_device first (what a GPU
// driver offers), Mesa's surfaceless platform as the fallback (PITFALLS.md).
#pragma once

#include <memory>
#include <string>

namespace aof::gl {

class HeadlessContext {
 public:
  // Makes the context current on this thread; throws aof::Error (Device) when none can be
  // made, saying what was tried.
  static std::unique_ptr<HeadlessContext> create();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  const std::string& platform() const { return platform_; }  // "device" or "surfaceless"
  std::string renderer() const;                              // GL_RENDERER
  std::string version() const;                               // GL_VERSION

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string platform_;
};

}  // namespace aof::gl
