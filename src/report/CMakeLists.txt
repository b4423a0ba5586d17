# Module report: the static HTML report rebuilt from a results folder (vbi report DIR).
# The stylesheet is the data file styles/report.css, found like the shaders. Thumbnails
# are JPEG when libjpeg (Debian: libjpeg-dev) is found, PNG otherwise.
vbi_add_module(report
  SOURCES src/report.cpp src/results.cpp src/analysis.cpp src/sections_model.cpp
          src/sections_response.cpp src/sections_summary.cpp src/media.cpp src/thumbnail.cpp
          src/html.cpp src/json_view.cpp src/csv.cpp src/decimate.cpp src/ticks.cpp
          src/base64.cpp src/svg_plot.cpp src/sections_sweep.cpp
          src/sections_envelopes.cpp
  PUBLIC_DEPS vbi::core
  PRIVATE_DEPS vbi::road PNG::PNG Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
find_package(JPEG QUIET)
if(JPEG_FOUND)
  target_link_libraries(vbi_report PRIVATE JPEG::JPEG)
  target_compile_definitions(vbi_report PRIVATE VBI_HAVE_JPEG=1)
else()
  message(STATUS "libjpeg not found (Debian: libjpeg-dev): report thumbnails will be PNG")
endif()
