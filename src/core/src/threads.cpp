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
  // Not yet loaded (the executable opens CHOLMOD, and with it OpenBLAS and libgomp, on its
  // first factorization: src/cli/src/cholmod_on_demand.cpp): both read these when they are
  // loaded, and OpenBLAS then starts no thread pool at all. Before this, `vbi run` set
  // nothing there, and OpenBLAS ran CHOLMOD's supernodal factorizations on two threads
  // inside the two workers, its idle threads spinning after each (0.8 % of a warm default
  // study's CPU time in exec_blas_async, and as much in sched_yield).
  setenv("OPENBLAS_NUM_THREADS", "1", 1);
  setenv("OMP_NUM_THREADS", "1", 1);
  // Already loaded (libraries and tests link CHOLMOD as usual): OpenBLAS's public entry
  // point (cblas.h), void openblas_set_num_threads(int).
  using SetThreads = void (*)(int);
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace vbi
