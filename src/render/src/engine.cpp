#include "vbi/render/engine.h"

#include <fmt/format.h>

#include "osmesa_engine.h"
#include "vbi/core/error.h"
#include "vbi/core/text.h"

namespace vbi::render {
namespace {

// Draws nothing: keeps counters and hands back a frame of the sky's horizon
// colour, so code around the GPU can be tested quickly and without Mesa.
class NullEngine final : public Engine {
 public:
  explicit NullEngine(const EngineOptions& o) : width_(o.width), height_(o.height) {}
  std::string_view name() const override { return "null"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  void set_glyph_texture(const GlyphTexture&) override {}
  void draw(const DrawList& list) override {
    ++stats_.frames;
    stats_.last_triangles = list.mesh.triangle_count();
    stats_.last_overlay_vertices = list.overlay.size();
    const auto& c = list.lighting.horizon_colour;
    colour_ = {static_cast<std::uint8_t>(255 * c.x()), static_cast<std::uint8_t>(255 * c.y()),
               static_cast<std::uint8_t>(255 * c.z())};
  }
  Image read_back() override { return Image(width_, height_, colour_[0], colour_[1], colour_[2]); }
  const NullEngineStats& stats() const { return stats_; }

 private:
  int width_, height_;
  NullEngineStats stats_;
  std::array<std::uint8_t, 3> colour_{0, 0, 0};
};

}  // namespace

const std::vector<std::string>& known_backends() {
  static const std::vector<std::string> names{"osmesa", "null"};
  return names;
}

namespace {
[[noreturn]] void unknown_backend(std::string_view backend) {
  std::string known;
  for (const auto& n : known_backends()) known += (known.empty() ? "" : ", ") + n;
  const auto hint = closest_match(backend, known_backends());
  throw InputError(fmt::format("unknown render backend '{}'{}; known backends: {}", backend,
                               hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint),
                               known));
}

}  // namespace

std::unique_ptr<Engine> make_engine(std::string_view backend, const EngineOptions& options) {
  if (backend == "osmesa") return make_osmesa_engine(options);
  if (backend == "null") return std::make_unique<NullEngine>(options);
  unknown_backend(backend);
}

std::unique_ptr<Engine> EnginePool::take(std::string_view backend, const EngineOptions& options) {
  {
    std::lock_guard lock(mutex_);
    for (auto it = idle_.begin(); it != idle_.end(); ++it)
      if (it->backend == backend && it->options.width == options.width &&
          it->options.height == options.height && it->options.msaa == options.msaa) {
        auto engine = std::move(it->engine);
        idle_.erase(it);
        return engine;
      }
    ++made_;
  }
  return make_engine(backend, options);  // outside the lock: a context takes a while
}

void EnginePool::give(std::string_view backend, const EngineOptions& options,
                      std::unique_ptr<Engine> engine) {
  if (!engine) return;
  std::lock_guard lock(mutex_);
  idle_.push_back({std::string(backend), options, std::move(engine)});
}

std::shared_ptr<const void> EnginePool::shared(
    const std::string& key, const std::function<std::shared_ptr<const void>()>& make) {
  std::lock_guard lock(mutex_);
  auto& slot = shared_[key];
  if (!slot) slot = make();  // under the lock: two renderers never make the same atlas
  return slot;
}

int EnginePool::made() const {
  std::lock_guard lock(mutex_);
  return made_;
}

void require_backend(std::string_view backend) {
  if (backend == "osmesa") return require_osmesa();
  if (backend == "null") return;
  unknown_backend(backend);
}

const NullEngineStats& null_engine_stats(const Engine& engine) {
  const auto* null = dynamic_cast<const NullEngine*>(&engine);
  if (null == nullptr)
    throw Error(fmt::format("null_engine_stats: engine is '{}', not 'null'", engine.name()));
  return null->stats();
}

}  // namespace vbi::render
