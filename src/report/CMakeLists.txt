# Module report: the static HTML report rebuilt from a results folder (vbi report DIR).
# The stylesheet is the data file styles/report.css, found like the shaders.
vbi_add_module(report
  SOURCES src/report.cpp src/results.cpp src/sections_model.cpp src/sections_response.cpp
          src/media.cpp src/html.cpp src/json_view.cpp src/csv.cpp src/decimate.cpp
          src/ticks.cpp src/base64.cpp src/svg_plot.cpp
  PUBLIC_DEPS vbi::core
  PRIVATE_DEPS vbi::road nlohmann_json::nlohmann_json fmt::fmt)
