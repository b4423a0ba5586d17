// The CHOLMOD functions vbi calls, defined in the executable and forwarded to
// libcholmod.so.3, which is opened with dlopen on the first call.
//
// Why: libcholmod brings OpenBLAS (built for every CPU kind, thousands of relocations,
// and a thread pool started from its constructor), LAPACK, gfortran and libgomp. Linked
// normally they cost every `vbi` process about 4 ms before main, also `vbi --version`,
// `validate` and `report`, which never factor a matrix. Only the executable does this:
// libraries and tests link CHOLMOD as usual.
//
// The executable is linked with --as-needed (src/cli/CMakeLists.txt): should a CHOLMOD
// function be called that is not forwarded here, the linker resolves it from libcholmod
// as before and keeps the library in the executable's needed list, so a missing entry
// here costs start-up time, never correctness. The definitions below must match
// cholmod.h: the compiler checks them against its declarations.
#include <cholmod.h>
#include <dlfcn.h>
#include <fmt/format.h>

#include "vbi/core/error.h"

namespace {

// The soname of CHOLMOD in Debian 12 (package libcholmod3).
constexpr const char* kLibrary = "libcholmod.so.3";

void* library() {
  // Loaded once per process and never closed (OpenBLAS's threads live in it).
  static void* const handle = dlopen(kLibrary, RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw vbi::SolverError(fmt::format(
        "cannot load {} ({}): install the Debian package libcholmod3 (SuiteSparse CHOLMOD)",
        kLibrary, why ? why : "not found"));
  }
  return handle;
}

template <class Function>
Function* real(const char* name) {
  void* f = dlsym(library(), name);
  if (f == nullptr) throw vbi::SolverError(fmt::format("{} has no function {}", kLibrary, name));
  return reinterpret_cast<Function*>(f);
}

}  // namespace

extern "C" {

int cholmod_start(cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_start)>("cholmod_start");
  return f(common);
}

int cholmod_finish(cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_finish)>("cholmod_finish");
  return f(common);
}

cholmod_factor* cholmod_analyze(cholmod_sparse* a, cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_analyze)>("cholmod_analyze");
  return f(a, common);
}

int cholmod_factorize(cholmod_sparse* a, cholmod_factor* l, cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_factorize)>("cholmod_factorize");
  return f(a, l, common);
}

int cholmod_free_factor(cholmod_factor** l, cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_free_factor)>("cholmod_free_factor");
  return f(l, common);
}

int cholmod_free_dense(cholmod_dense** x, cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_free_dense)>("cholmod_free_dense");
  return f(x, common);
}

int cholmod_solve2(int sys, cholmod_factor* l, cholmod_dense* b, cholmod_sparse* bset,
                   cholmod_dense** x, cholmod_sparse** xset, cholmod_dense** y, cholmod_dense** e,
                   cholmod_common* common) {
  static auto* const f = real<decltype(cholmod_solve2)>("cholmod_solve2");
  return f(sys, l, b, bset, x, xset, y, e, common);
}

}  // extern "C"
