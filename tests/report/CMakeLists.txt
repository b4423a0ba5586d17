# Tests for src/report: plot pieces (decimation, ticks, base64, CSV) and whole reports of
# a synthetic study, including a headless-Chromium load (skipped without /usr/bin/chromium).
vbi_add_test(test_report
  SOURCES test_pieces.cpp test_report.cpp test_chromium.cpp synthetic_results.cpp html_check.cpp
  DEPS vbi::report vbi::core PNG::PNG nlohmann_json::nlohmann_json fmt::fmt
  LABELS report)
target_compile_definitions(test_report PRIVATE VBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
