// The MPI functions vbi calls, defined in the executable and forwarded to the MPI library
// (VBI_MPI_LIBRARY, its soname found by CMake), which is opened with dlopen on the first
// call: only under mpirun (mpi::launched_by_mpi). Why: Open MPI's libmpi brings
// libopen-rte, libopen-pal, hwloc, libevent and libudev, about 0.7 ms of loading and
// relocation before main in every `vbi` process, `vbi --version` included.
//
// As with src/cholmod_on_demand.cpp, the executable is linked with --as-needed: a function
// used but not forwarded here is resolved from libmpi as before and keeps it in the
// needed list, which costs start-up time, never correctness (tests/cli/test_startup.cpp
// checks that libmpi is not mapped). The definitions must match mpi.h: the compiler checks
// them against its declarations.
#include "mpi_on_demand.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <mpi.h>

#include "vbi/core/error.h"

#ifdef VBI_MPI_LIBRARY

namespace {

void* library() {
  // Opened once per process, never closed. RTLD_GLOBAL: Open MPI's own plugins (mca_*.so)
  // resolve libmpi's symbols from the global scope.
  static void* const handle = dlopen(VBI_MPI_LIBRARY, RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw vbi::Error(fmt::format(
        "started by an MPI launcher but cannot load {} ({}): install the MPI library vbi was "
        "built with (Debian: libopenmpi3), or run vbi without mpirun",
        VBI_MPI_LIBRARY, why ? why : "not found"));
  }
  return handle;
}

void* symbol(const char* name) {
  void* p = dlsym(library(), name);
  if (p == nullptr) throw vbi::Error(fmt::format("{} has no symbol {}", VBI_MPI_LIBRARY, name));
  return p;
}

template <class Function>
Function* real(const char* name) {
  return reinterpret_cast<Function*>(symbol(name));
}

}  // namespace

namespace vbi::cli::mpi {

#if defined(OPEN_MPI)
// The objects Open MPI's mpi.h names in its OMPI_PREDEFINED_GLOBAL macros.
MPI_Comm comm_world() {
  static const auto h = static_cast<MPI_Comm>(symbol("ompi_mpi_comm_world"));
  return h;
}
MPI_Datatype type_char() {
  static const auto h = static_cast<MPI_Datatype>(symbol("ompi_mpi_char"));
  return h;
}
MPI_Datatype type_byte() {
  static const auto h = static_cast<MPI_Datatype>(symbol("ompi_mpi_byte"));
  return h;
}
MPI_Datatype type_int64() {
  static const auto h = static_cast<MPI_Datatype>(symbol("ompi_mpi_int64_t"));
  return h;
}
#else
MPI_Comm comm_world() { return MPI_COMM_WORLD; }
MPI_Datatype type_char() { return MPI_CHAR; }
MPI_Datatype type_byte() { return MPI_BYTE; }
MPI_Datatype type_int64() { return MPI_INT64_T; }
#endif

}  // namespace vbi::cli::mpi

extern "C" {

int MPI_Init_thread(int* argc, char*** argv, int required, int* provided) {
  static auto* const f = real<decltype(MPI_Init_thread)>("MPI_Init_thread");
  return f(argc, argv, required, provided);
}

int MPI_Finalize(void) {
  static auto* const f = real<decltype(MPI_Finalize)>("MPI_Finalize");
  return f();
}

int MPI_Comm_rank(MPI_Comm comm, int* rank) {
  static auto* const f = real<decltype(MPI_Comm_rank)>("MPI_Comm_rank");
  return f(comm, rank);
}

int MPI_Comm_size(MPI_Comm comm, int* size) {
  static auto* const f = real<decltype(MPI_Comm_size)>("MPI_Comm_size");
  return f(comm, size);
}

int MPI_Send(const void* buf, int count, MPI_Datatype type, int dest, int tag, MPI_Comm comm) {
  static auto* const f = real<decltype(MPI_Send)>("MPI_Send");
  return f(buf, count, type, dest, tag, comm);
}

int MPI_Recv(void* buf, int count, MPI_Datatype type, int source, int tag, MPI_Comm comm,
             MPI_Status* status) {
  static auto* const f = real<decltype(MPI_Recv)>("MPI_Recv");
  return f(buf, count, type, source, tag, comm, status);
}

int MPI_Probe(int source, int tag, MPI_Comm comm, MPI_Status* status) {
  static auto* const f = real<decltype(MPI_Probe)>("MPI_Probe");
  return f(source, tag, comm, status);
}

int MPI_Iprobe(int source, int tag, MPI_Comm comm, int* flag, MPI_Status* status) {
  static auto* const f = real<decltype(MPI_Iprobe)>("MPI_Iprobe");
  return f(source, tag, comm, flag, status);
}

int MPI_Get_count(const MPI_Status* status, MPI_Datatype type, int* count) {
  static auto* const f = real<decltype(MPI_Get_count)>("MPI_Get_count");
  return f(status, type, count);
}

}  // extern "C"

#else  // no MPI library file known to CMake: linked as usual, handles are the macros

namespace vbi::cli::mpi {

MPI_Comm comm_world() { return MPI_COMM_WORLD; }
MPI_Datatype type_char() { return MPI_CHAR; }
MPI_Datatype type_byte() { return MPI_BYTE; }
MPI_Datatype type_int64() { return MPI_INT64_T; }

}  // namespace vbi::cli::mpi

#endif  // VBI_MPI_LIBRARY
