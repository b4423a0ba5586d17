# Cost of the deck envelopes (src/simulation/src/envelope.cpp) on a small arch run.
vbi_add_bench(bench_envelope SOURCES bench_envelope.cpp DEPS vbi::simulation)
target_compile_definitions(bench_envelope PRIVATE VBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
