# Module media: what a finished study looks like — frames, stills, animations, and the
# comparison of two results folders' pictures. Above simulation (it reads outcomes) and
# render (it draws them); simulation itself no longer links the renderer.
vbi_add_module(media
  SOURCES src/render_outputs.cpp src/compare.cpp
  PUBLIC_DEPS vbi::simulation vbi::render nlohmann_json::nlohmann_json
  PRIVATE_DEPS vbi::core fmt::fmt TBB::tbb)
