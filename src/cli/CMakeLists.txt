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
    # libmpi is opened with dlopen under mpirun only (src/mpi_on_demand.cpp), by its soname:
    # read from the library CMake found (objdump -p), else the libtool-style file name
    # (libmpi.so.40.30.4 -> libmpi.so.40).
    # (An MPI found without a library file, e.g. behind a compiler wrapper, is linked as
    # usual.)
    set(_vbi_mpi_soname "")
    list(LENGTH MPI_C_LIBRARIES _vbi_mpi_libs)
    if(_vbi_mpi_libs GREATER 0)
      list(GET MPI_C_LIBRARIES 0 _vbi_mpi_lib)
      if(EXISTS "${_vbi_mpi_lib}")
        file(REAL_PATH "${_vbi_mpi_lib}" _vbi_mpi_real)
        get_filename_component(_vbi_mpi_soname "${_vbi_mpi_real}" NAME)
        string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" _vbi_mpi_soname
                             "${_vbi_mpi_soname}")
        if(CMAKE_OBJDUMP)
          execute_process(COMMAND "${CMAKE_OBJDUMP}" -p "${_vbi_mpi_real}"
                          OUTPUT_VARIABLE _vbi_dump ERROR_QUIET)
          if(_vbi_dump MATCHES "SONAME +([^ \n]+)")
            set(_vbi_mpi_soname "${CMAKE_MATCH_1}")
          endif()
        endif()
      endif()
    endif()
    target_sources(vbi PRIVATE src/mpi_run.cpp src/mpi_on_demand.cpp)
    target_compile_definitions(vbi PRIVATE VBI_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
    if(_vbi_mpi_soname)
      target_compile_definitions(vbi PRIVATE VBI_MPI_LIBRARY="${_vbi_mpi_soname}")
      set(_vbi_mpi_how "${_vbi_mpi_soname} opened under mpirun")
    else()
      set(_vbi_mpi_how "linked")
    endif()
    target_link_libraries(vbi PRIVATE MPI::MPI_C)
    message(STATUS "vbi: MPI support on (MPI ${MPI_C_VERSION}, ${_vbi_mpi_how})")
  else()
    message(STATUS "vbi: MPI not found, vbi run is serial under mpirun")
  endif()
endif()
