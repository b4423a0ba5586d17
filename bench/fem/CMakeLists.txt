# Assembly, factorization and 50-mode extraction for generated space frames, and
# many-mode extraction (single shift vs spectrum slicing) for the CFST arch bridge.
vbi_add_bench(bench_fem SOURCES bench_fem.cpp DEPS vbi::fem vbi::linsolve vbi::bridges fmt::fmt)
# The Lanczos step's Gram-Schmidt pass (BM_GramSchmidtPass) uses linsolve's private kernels.
target_include_directories(bench_fem PRIVATE ${PROJECT_SOURCE_DIR}/src/linsolve/src)
