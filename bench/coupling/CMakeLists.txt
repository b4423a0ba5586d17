# Coupled vehicle-bridge stepping: modal against full-FE bridge on a ~10,000-DOF arch.
vbi_add_bench(bench_coupling SOURCES bench_coupling.cpp DEPS vbi::simulation vbi::coupling vbi::bridges fmt::fmt)
# The modal step's hottest loops against this machine's multiply-add peak.
vbi_add_bench(bench_roofline SOURCES bench_roofline.cpp DEPS vbi::coupling)
target_include_directories(bench_roofline PRIVATE ${PROJECT_SOURCE_DIR}/src/coupling/src)
