#pragma once
// The small engine/framebuffer interface the renderer draws through. The scene is
// prepared on the CPU as a DrawList (one lit triangle mesh, 2D overlay triangles
// and a glyph atlas); a backend rasterises it into its framebuffer and reads it
// back. Backends: "osmesa" (Mesa llvmpipe, core-profile OpenGL 3.3, off-screen)
// and "null" (draws nothing, for fast tests of everything around the GPU).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "vbi/render/image.h"

namespace vbi::render {

struct MeshVertex {
  float position[3];  ///< m, global
  float normal[3];    ///< unit, global
  float colour[4];    ///< sRGB 0..1, alpha unused (opaque)
};

/// Indexed triangles, three indices per triangle.
struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;
  /// Index position from which the triangles belong to closed solids (tubes, boxes, the
  /// vehicles), wound counter-clockwise seen from outside: their back faces are never
  /// visible and the engine culls them. Before it, open surfaces (water, deck slab) are
  /// drawn from both sides. Clamped to indices.size(); by default there are no solids.
  std::size_t solid_begin = static_cast<std::size_t>(-1);
  /// Index position before which the triangles are a static background (water, approach
  /// roads; drawn from both sides, before solid_begin), and the vertices they use come
  /// first. The engine draws them and the sky once and copies that picture (colour and
  /// depth) into later frames while the background, the camera and the light stay the
  /// same; 0 = none.
  std::size_t background_end = 0;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

/// A 2D overlay vertex in pixels from the top-left corner. u < 0 draws the
/// vertex colour; otherwise the colour is modulated by the glyph atlas coverage.
struct OverlayVertex {
  float x, y;       ///< pixels
  float u, v;       ///< atlas texture coordinates 0..1, or u < 0 for solid colour
  float colour[4];  ///< sRGB 0..1 with alpha
};

/// Single-channel coverage texture holding the overlay font glyphs.
struct GlyphTexture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> coverage;  ///< width * height, row 0 at the top
};

struct Lighting {
  Eigen::Vector3f sun_direction{0.4f, -0.5f, 0.75f};    ///< unit, towards the sun
  Eigen::Vector3f sun_colour{1.0f, 0.96f, 0.9f};        ///< linear intensity
  Eigen::Vector3f sky_ambient{0.36f, 0.40f, 0.48f};     ///< hemisphere light from above
  Eigen::Vector3f ground_ambient{0.16f, 0.15f, 0.13f};  ///< hemisphere light from below
  Eigen::Vector3f zenith_colour{0.23f, 0.42f, 0.72f};   ///< sRGB sky straight up
  Eigen::Vector3f horizon_colour{0.78f, 0.85f, 0.92f};  ///< sRGB sky at the horizon
  float fog_start = 0;     ///< m, distance from the eye where haze begins, >= 0
  float fog_distance = 0;  ///< m, haze e-folding distance beyond fog_start; 0 = no haze
};

struct DrawList {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();         ///< world -> eye
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();   ///< eye -> clip
  Eigen::Vector3f camera_position = Eigen::Vector3f::Zero();  ///< m, global
  Lighting lighting;
  Mesh mesh;                           ///< lit, depth-tested geometry
  std::vector<OverlayVertex> overlay;  ///< triangles, drawn last, in order, blended
  /// Rows from the top that the sky and the mesh may cover (0 = all): the frame's strip
  /// below them is covered by an opaque overlay, and llvmpipe drops what it cannot see.
  int scene_rows = 0;
  /// Overlay vertices [overlay_kept_begin, overlay_kept_end) lie in rows at or below
  /// scene_rows (the strip) and do not change from frame to frame; none of the overlay
  /// before them reaches those rows. An engine that keeps a background picture may keep
  /// them in it, drawn after the sky, and draw only the rest of the overlay per frame.
  std::size_t overlay_kept_begin = 0, overlay_kept_end = 0;
};

/// A framebuffer of fixed size and the means to draw a DrawList into it.
class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string_view name() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  /// Uploads the glyph atlas used by overlay vertices with u >= 0.
  virtual void set_glyph_texture(const GlyphTexture& texture) = 0;
  /// Draws into the framebuffer and returns when drawing has finished.
  virtual void draw(const DrawList& list) = 0;
  /// Starts drawing and returns while the driver may still be drawing (its rasteriser
  /// threads); read_back() waits for it. The engine copies what it needs from `list`.
  virtual void submit(const DrawList& list) { draw(list); }
  /// Copies the (resolved) framebuffer out, rows top to bottom.
  virtual Image read_back() = 0;
};

struct EngineOptions {
  int width = 1280;  ///< pixels
  int height = 720;  ///< pixels
  int msaa = 4;      ///< samples; clamped to what the driver supports
};

/// Names accepted by make_engine().
const std::vector<std::string>& known_backends();
/// Throws vbi::InputError listing known_backends() for an unknown name, vbi::Error if
/// the backend cannot start (no OSMesa context).
std::unique_ptr<Engine> make_engine(std::string_view backend, const EngineOptions& options);

/// Engines kept for reuse by the Renderers of one job. Making an OSMesa engine (a context,
/// its framebuffers and programs) and its first frames, on which llvmpipe JIT-compiles the
/// shader variants, cost about 0.3 s of CPU on the arch study: more than a frame. A job that
/// makes a renderer per still, per poster and per worker pays that each time unless the
/// engines are handed on. Thread-safe; an engine taken is used by one thread at a time and
/// draws the same whoever used it before (every draw sets all of its state).
class EnginePool {
 public:
  /// An idle engine of this backend and size, or a new one (make_engine()).
  std::unique_ptr<Engine> take(std::string_view backend, const EngineOptions& options);
  /// Keeps `engine` (made by take() with these arguments) for the next take().
  void give(std::string_view backend, const EngineOptions& options, std::unique_ptr<Engine> engine);
  /// Engines made by take() so far (for tests).
  int made() const;
  /// Something immutable the job's renderers share, made by `make` on the first request
  /// for `key` (the overlay font atlas of a size: FreeType rasterises it in about as long
  /// as a frame's draw, and there is a renderer per still, poster and worker).
  std::shared_ptr<const void> shared(const std::string& key,
                                     const std::function<std::shared_ptr<const void>()>& make);

 private:
  struct Idle {
    std::string backend;
    EngineOptions options;
    std::unique_ptr<Engine> engine;
  };
  mutable std::mutex mutex_;
  std::vector<Idle> idle_;
  int made_ = 0;
  std::map<std::string, std::shared_ptr<const void>> shared_;
};

/// Throws what make_engine() would when `backend` cannot start on this machine (for
/// "osmesa": libOSMesa.so.8 cannot be loaded; the message names the Debian package), without
/// making a context, so that a run needing frames can fail before it solves.
void require_backend(std::string_view backend);

/// The null backend's counters, for tests: how much it was asked to draw.
struct NullEngineStats {
  long frames = 0;
  std::size_t last_triangles = 0;
  std::size_t last_overlay_vertices = 0;
};
/// Stats of a null engine; throws vbi::Error if `engine` is another backend.
const NullEngineStats& null_engine_stats(const Engine& engine);

}  // namespace vbi::render
