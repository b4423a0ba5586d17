#pragma once
// MPI's predefined handles for src/mpi_run.cpp, read when first used. With Open MPI,
// MPI_COMM_WORLD, MPI_CHAR, ... are addresses of objects inside libmpi; naming them in the
// executable would make the loader map libmpi and its dependencies (open-rte, open-pal,
// hwloc, libevent, udev) in every `vbi` process. src/mpi_on_demand.cpp opens libmpi
// with dlopen on the first MPI call instead and looks these objects up there. With an MPI
// whose handles are constants (MPICH) they are the constants.
#include <mpi.h>

namespace vbi::cli::mpi {

MPI_Comm comm_world();      ///< MPI_COMM_WORLD
MPI_Datatype type_char();   ///< MPI_CHAR
MPI_Datatype type_byte();   ///< MPI_BYTE
MPI_Datatype type_int64();  ///< MPI_INT64_T

}  // namespace vbi::cli::mpi
