// libepoxy first: its headers must precede any other GL or EGL header (PITFALLS.md).
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <aof/error.h>
#include <aof_gl/headless_context.h>

#include <cstring>
#include <string>
#include <vector>

namespace aof::gl {
namespace {

bool hasExtension(const char* extensions, const char* name) {
  if (!extensions) return false;
  const std::size_t length = std::strlen(name);
  for (const char* at = std::strstr(extensions, name); at; at = std::strstr(at + 1, name))
    if ((at == extensions || at[-1] == ' ') && (at[length] == ' ' || at[length] == '\0')) return true;
  return false;
}

// Initialises the display and creates a current GL 4.5 core context without config or
// surface (EGL_KHR_no_config_context, EGL_KHR_surfaceless_context).
bool makeContext(EGLDisplay display, EGLContext& context) {
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) return false;
  if (!eglBindAPI(EGL_OPENGL_API)) return false;
  const EGLint attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) {
    eglTerminate(display);
    return false;
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create() {
  std::unique_ptr<HeadlessContext> result(new HeadlessContext());
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::vector<std::string> tried;
  EGLContext context = EGL_NO_CONTEXT;
  if (hasExtension(clientExtensions, "EGL_EXT_platform_device") &&
      hasExtension(clientExtensions, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count)) {
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (makeContext(display, context)) {
          result->display_ = display;
          result->context_ = context;
          result->platform_ = "device";
          return result;
        }
      }
    }
    tried.push_back("EGL_EXT_platform_device (" + std::to_string(count) + " devices)");
  }
  if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (makeContext(display, context)) {
      result->display_ = display;
      result->context_ = context;
      result->platform_ = "surfaceless";
      return result;
    }
    tried.push_back("EGL_MESA_platform_surfaceless");
  }
  std::string what;
  for (const auto& t : tried) what += (what.empty() ? "" : ", ") + t;
  fail(ErrorKind::Device, "no headless OpenGL 4.5 core context could be made (tried: ",
       what.empty() ? "nothing; EGL offers neither platform extension" : what, ")");
}

HeadlessContext::~HeadlessContext() {
  auto display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  eglTerminate(display);
}

std::string HeadlessContext::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }
std::string HeadlessContext::version() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }

}  // namespace aof::gl
