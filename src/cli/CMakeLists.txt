# The `vbi` command line: one cmd_NAME.cpp per subcommand, listed in registry.cpp.
add_executable(vbi src/main.cpp src/registry.cpp src/cmd_run.cpp src/cmd_modal.cpp
                   src/cmd_validate.cpp src/cmd_report.cpp src/cmd_export.cpp src/cmd_compare.cpp
                   src/cmd_merge.cpp src/cholmod_on_demand.cpp)
target_include_directories(vbi PRIVATE src)
target_link_libraries(vbi PRIVATE vbi::simulation vbi::media vbi::render vbi::report vbi::core
                                  SuiteSparse::CHOLMOD
                                  CLI11::CLI11 fmt::fmt vbi_options ${CMAKE_DL_LIBS})
# Start-up in milliseconds: libcholmod (and OpenBLAS behind it) is opened on first use by
# src/cholmod_on_demand.cpp, libOSMesa by the render module; --as-needed keeps the linker
# from recording libraries whose every symbol is already defined.
target_link_options(vbi PRIVATE -Wl,--as-needed)
install(TARGETS vbi RUNTIME DESTINATION bin)

# MPI (OpenMPI from Debian: libopenmpi-dev, openmpi-bin): `mpirun -np N vbi run ...` spreads
# the tasks over the ranks (src/mpi_run.cpp). Without MPI, or with -DVBI_WITH_MPI=OFF, vbi
# builds as before and runs serially under mpirun.
option(VBI_WITH_MPI "Build MPI support into vbi run when MPI is found" ON)
if(VBI_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    target_sources(vbi PRIVATE src/mpi_run.cpp)
    target_compile_definitions(vbi PRIVATE VBI_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
    target_link_libraries(vbi PRIVATE MPI::MPI_C)
    message(STATUS "vbi: MPI support on (MPI ${MPI_C_VERSION})")
  else()
    message(STATUS "vbi: MPI not found, vbi run is serial under mpirun")
  endif()
endif()
