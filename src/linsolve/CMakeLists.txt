# Module linsolve: sparse Cholesky (CHOLMOD) and the shift-invert eigensolvers (Spectra's for
# one shift, thick-restart Lanczos in spectrum slicing).
vbi_add_module(linsolve
  SOURCES src/cholmod_factor.cpp src/cholmod_session.cpp src/eigen.cpp src/ldlt_factor.cpp
    src/thick_lanczos.cpp src/block_lanczos.cpp src/basis_kernels.cpp src/mass_product.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS SuiteSparse::CHOLMOD Spectra::Spectra vbi::core TBB::tbb)
