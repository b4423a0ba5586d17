#pragma once
// How many worker threads a run uses, and keeping the BLAS library from adding its
// own threads underneath them.
namespace vbi {

/// Worker threads for `--jobs N`: N when N > 0; 0 means every core this process may run on
/// (its CPU affinity mask, so `taskset` and container limits are honoured). At least 1.
int resolve_jobs(int requested);

/// Pins OpenBLAS (and OpenMP, which CHOLMOD uses) to one thread, whether already loaded or
/// loaded later (through the environment). Call before starting worker threads. vbi spreads
/// cases and realisations over the cores itself; BLAS threads inside those workers would
/// oversubscribe the machine, and a reduction split over a varying number of BLAS threads
/// could change the last bits of a result with the thread count. Other BLAS libraries are
/// left alone (the reference BLAS is single-threaded). Looked up with dlsym, so vbi does not
/// link OpenBLAS by name; OPENBLAS_NUM_THREADS and OMP_NUM_THREADS are overridden.
void use_single_threaded_blas();

}  // namespace vbi
