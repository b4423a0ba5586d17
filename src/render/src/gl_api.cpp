#include "gl_api.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "vbi/core/error.h"

namespace vbi::render {
namespace {

// The soname of Mesa's off-screen library in Debian 12 (package libosmesa6).
constexpr const char* kLibrary = "libOSMesa.so.8";
constexpr const char* kMissing =
    "frames need Mesa's off-screen renderer: install the Debian package libosmesa6 "
    "(apt-get install libosmesa6), or run without frames (vbi run --no-render)";

struct Loaded {
  OsmesaApi api;
  std::string error;  ///< empty when every entry point was found
};

template <class Pointer>
bool find(void* library, const char* name, Pointer& out, std::string& error) {
  out = reinterpret_cast<Pointer>(dlsym(library, name));
  if (out == nullptr && error.empty())
    error = fmt::format("{} has no function {} ({})", kLibrary, name, kMissing);
  return out != nullptr;
}

std::unique_ptr<Loaded> load() {
  auto l = std::make_unique<Loaded>();
  // Never closed: Mesa and LLVM register handlers that must outlive every context.
  // VBI_OSMESA_LIBRARY names another file (a Mesa built elsewhere, or none, for tests).
  const char* override_name = std::getenv("VBI_OSMESA_LIBRARY");
  const std::string name = override_name && *override_name ? override_name : kLibrary;
  void* library = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    l->error = fmt::format("cannot load {} ({}): {}", name, why ? why : "not found", kMissing);
    return l;
  }
  auto& a = l->api;
  find(library, "OSMesaCreateContextAttribs", a.create_context_attribs, l->error);
  find(library, "OSMesaMakeCurrent", a.make_current, l->error);
  find(library, "OSMesaGetCurrentContext", a.get_current_context, l->error);
  find(library, "OSMesaDestroyContext", a.destroy_context, l->error);
  find(library, "OSMesaGetProcAddress", a.get_proc_address, l->error);
  if (!l->error.empty()) return l;
  // GL functions: Mesa's dispatch stubs through OSMesaGetProcAddress, else the library's
  // own export of the same name.
  auto resolve = [&](const char* name, auto& out) {
    using Pointer = std::remove_reference_t<decltype(out)>;
    out = reinterpret_cast<Pointer>(a.get_proc_address(name));
    if (out == nullptr) find(library, name, out, l->error);
  };
#define VBI_GL_RESOLVE(name) resolve(#name, a.gl.name);
  VBI_GL_FUNCTIONS(VBI_GL_RESOLVE)
#undef VBI_GL_RESOLVE
  return l;
}

}  // namespace

const OsmesaApi& osmesa_api() {
  // The process's one copy of the library's entry points (not model state): loaded once,
  // on first use, so that runs without frames never map Mesa and LLVM.
  static const std::unique_ptr<Loaded> loaded = load();
  if (!loaded->error.empty()) throw Error(loaded->error);
  return loaded->api;
}

}  // namespace vbi::render
