#include "vbi/core/threads.h"

#include <dlfcn.h>
#include <sched.h>

#include <cstdlib>
#include <thread>

namespace vbi {

int resolve_jobs(int requested) {
  if (requested > 0) return requested;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

void use_single_threaded_blas() {
  // OpenBLAS's public entry point (cblas.h): void openblas_set_num_threads(int).
  using SetThreads = void (*)(int);
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace vbi
