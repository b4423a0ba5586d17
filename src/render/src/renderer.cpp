#include "vbi/render/renderer.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "font_atlas.h"
#include "mesh_builder.h"
#include "vbi/core/data_paths.h"
#include "vbi/core/error.h"
#include "vbi/render/camera.h"
#include "vbi/render/colour_map.h"

namespace vbi::render {

// ---------------------------------------------------------------- amplification

double characteristic_span(const fem::Model& model) {
  std::vector<double> xs;
  for (const auto& s : model.supports)
    if (s.node >= 0 && s.node < static_cast<int>(model.nodes.size()))
      xs.push_back(model.nodes[static_cast<std::size_t>(s.node)].position.x());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const auto& n : model.nodes) {
    lo = lo.cwiseMin(n.position);
    hi = hi.cwiseMax(n.position);
  }
  const double extent = model.nodes.empty() ? 1.0 : (hi - lo).maxCoeff();
  std::sort(xs.begin(), xs.end());
  // Support nodes closer than 2 % of the model (twin bearings, springings) form one station.
  double span = 0;
  for (std::size_t k = 1; k < xs.size(); ++k)
    if (xs[k] - xs[k - 1] > 0.02 * extent) span = std::max(span, xs[k] - xs[k - 1]);
  return span > 0 ? span : std::max(extent, 1e-3);
}

double automatic_amplification(const fem::Model& model, double max_abs_displacement_m) {
  if (!std::isfinite(max_abs_displacement_m) || max_abs_displacement_m <= 0) return 1.0;
  const double target = 0.05 * characteristic_span(model);
  const double raw = target / max_abs_displacement_m;
  if (raw <= 1.0) return 1.0;  // already visible: never shrink the deformation
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double nice = decade;
  for (double m : {2.0, 5.0, 10.0})
    if (m * decade <= raw * (1 + 1e-12)) nice = m * decade;
  return nice;
}

// ---------------------------------------------------------------- renderer

namespace {

Colour rgba(double r, double g, double b, double specular) {
  return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b),
          static_cast<float>(specular)};
}

bool contains(const std::string& s, std::initializer_list<const char*> words) {
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* w : words)
    if (lower.find(w) != std::string::npos) return true;
  return false;
}

const Colour kRibColour = rgba(0.74, 0.20, 0.14, 0.35);
const Colour kSteelColour = rgba(0.42, 0.47, 0.53, 0.35);
const Colour kConcreteColour = rgba(0.66, 0.65, 0.62, 0.08);
const Colour kCableColour = rgba(0.90, 0.90, 0.88, 0.45);
const Colour kWaterColour = rgba(0.16, 0.32, 0.40, 0.9);
const Colour kRoadColour = rgba(0.30, 0.30, 0.31, 0.05);
const Colour kSlabSideColour = rgba(0.70, 0.69, 0.66, 0.05);
const Colour kBodyColour = rgba(0.93, 0.60, 0.10, 0.5);
const Colour kPartColour = rgba(0.28, 0.29, 0.31, 0.3);
const Colour kTyreColour = rgba(0.07, 0.07, 0.07, 0.1);
const Colour kHubColour = rgba(0.78, 0.78, 0.80, 0.6);

bool is_tube(fem::ShapeKind k) {
  return k == fem::ShapeKind::kCircle || k == fem::ShapeKind::kTube ||
         k == fem::ShapeKind::kDumbbell || k == fem::ShapeKind::kFourTube;
}

Colour member_colour(const std::string& group, const fem::SectionShape& shape, bool truss) {
  if (contains(group, {"hanger", "suspender", "cable", "stay"})) return kCableColour;
  if (contains(group, {"rib", "arch", "brac", "wind", "strut", "chord"})) return kRibColour;
  if (contains(group, {"pier", "column", "tower", "abutment", "pylon"})) return kConcreteColour;
  if (contains(group, {"deck", "girder", "stringer", "floor", "cross"})) return kConcreteColour;
  if (truss) return kCableColour;
  return is_tube(shape.kind) ? kRibColour : kSteelColour;
}

/// The outline of a section as one or more profiles in the local (y, z) plane.
std::vector<Profile> section_profiles(const fem::Section& section, double min_size, int sides) {
  const auto& s = section.shape;
  const double d = std::max(s.diameter, min_size);
  const double w = std::max(s.width, min_size), h = std::max(s.height, min_size);
  switch (s.kind) {
    case fem::ShapeKind::kCircle:
    case fem::ShapeKind::kTube:
      return {circle_profile(0.5 * d, sides)};
    case fem::ShapeKind::kDumbbell: {
      // Two tubes stacked over the height, joined by the web plates.
      const double c = 0.5 * std::max(h - d, 0.0);
      return {circle_profile(0.5 * d, sides, {0, c}), circle_profile(0.5 * d, sides, {0, -c}),
              rectangle_profile(0.35 * d, 2 * c)};
    }
    case fem::ShapeKind::kFourTube: {
      const double cy = 0.5 * std::max(w - d, 0.0), cz = 0.5 * std::max(h - d, 0.0);
      std::vector<Profile> p;
      for (double sy : {-1.0, 1.0})
        for (double sz : {-1.0, 1.0})
          p.push_back(circle_profile(0.5 * d, sides, {sy * cy, sz * cz}));
      return p;
    }
    case fem::ShapeKind::kGeneric:
      if (s.width <= 0 || s.height <= 0) {
        // No outline given: a square of the section's own area, else the minimum size.
        const double side = std::max(section.area > 0 ? std::sqrt(section.area) : 0.0, min_size);
        return {rectangle_profile(side, side)};
      }
      return {rectangle_profile(w, h)};
    default:
      return {rectangle_profile(w, h)};
  }
}

/// The six planes of the view volume of a world -> clip matrix, unit normals pointing in:
/// G. Gribb, K. Hartmann, "Fast extraction of viewing frustum planes from the
/// world-view-projection matrix" (2001).
std::array<Eigen::Vector4d, 6> frustum_planes(const Eigen::Matrix4d& view_projection) {
  std::array<Eigen::Vector4d, 6> planes;
  for (int k = 0; k < 3; ++k) {
    planes[2 * k] = (view_projection.row(3) + view_projection.row(k)).transpose();
    planes[2 * k + 1] = (view_projection.row(3) - view_projection.row(k)).transpose();
  }
  for (auto& p : planes) p /= std::max(p.head<3>().norm(), 1e-300);
  return planes;
}

/// Whether a sphere reaches into the view volume. A margin of 1 % and 1 mm keeps members
/// touching the edge despite float rounding.
bool in_frustum(const std::array<Eigen::Vector4d, 6>& planes, const Eigen::Vector3d& centre,
                double radius) {
  const double r = 1.01 * radius + 1e-3;
  for (const auto& p : planes)
    if (p.head<3>().dot(centre) + p[3] < -r) return false;
  return true;
}

struct BeamSample {
  Eigen::Vector3d position;  // m, undeformed
  fem::PointInterpolation weights;
};

struct MemberDraw {
  bool truss = false;
  int beam = -1;  // index into Model::beams (beams only)
  /// Per end (start, end): the member continuing the same section through that
  /// node (for a shared mitred ring, no cap), and whether that member starts there.
  int partner[2] = {-1, -1};
  bool partner_starts_there[2] = {false, false};
  int node_i = -1, node_j = -1;     // trusses
  std::vector<BeamSample> samples;  // beams
  Eigen::Vector3d orientation = Eigen::Vector3d::UnitZ();
  std::vector<Profile> profiles;
  /// Round members: the same outline with fewer sides, coarsest first (sides in
  /// lod_sides), for when the tube is a few pixels wide; `profiles` is the finest.
  std::vector<std::vector<Profile>> lods;
  std::vector<int> lod_sides;
  double tube_radius = 0;  // m, radius of the drawn circles (0 = not round)
  Colour colour{};
  /// A deck member drawn under the slab (its top below the slab's underside, within 90 %
  /// of the deck width): hidden from a view that sees the slab from above and beside.
  bool under_slab = false;
};

/// Sides of a polygon that stays within `error_px` of a circle of radius `radius_px`:
/// its sagitta r (1 - cos(pi / n)) <= error, i.e. n >= pi / acos(1 - error / r).
int sides_for(double radius_px, double error_px) {
  // A view inside the member's bounding sphere sees it at no finite scale: the finest.
  if (!std::isfinite(radius_px)) return std::numeric_limits<int>::max();
  if (radius_px <= error_px) return 3;
  return static_cast<int>(std::ceil(std::numbers::pi / std::acos(1 - error_px / radius_px)));
}

/// Fills d.lods with the outline at fewer sides than `sides` (every even count from 4).
/// The square is the wide shot's level: its rib tubes, bracings and hangers are about a
/// pixel and a half across (radius under 0.85 px, where four sides stay within the
/// quarter pixel), and drawn with six they cost a third more triangles, the frame's
/// costliest part in llvmpipe at 4x MSAA (bench/render BM_ArchDraw).
void add_lods(MemberDraw& d, const fem::Section& section, double min_size, int sides) {
  for (int n : {4, 6, 8, 10})
    if (n < sides) {
      d.lods.push_back(section_profiles(section, min_size, n));
      d.lod_sides.push_back(n);
    }
  d.lod_sides.push_back(sides);
  d.tube_radius = 0.5 * std::max(section.shape.diameter, min_size);
}

struct DeckLineGeometry {
  double y = 0;
  struct Piece {
    double x0, x1;
    int beam;
  };
  std::vector<Piece> pieces;
};

std::string format_factor(double f) {
  if (std::abs(f - std::round(f)) < 1e-9 * std::max(1.0, f)) return fmt::format("{:.0f}", f);
  return fmt::format("{:.3g}", f);
}

/// m, from the first to the last axle plus a metre of overhang at each end.
double vehicle_length(const vehicle::VehicleModel& vm) {
  if (vm.tyres.empty()) return 4.0;
  double lo = 0, hi = 0;
  for (const auto& t : vm.tyres)
    lo = std::min(lo, t.position.x()), hi = std::max(hi, t.position.x());
  return hi - lo + 2.0;
}

}  // namespace

struct Renderer::Impl {
  fem::Model model;
  fem::Deck deck;
  RenderSettings settings;
  double amplification = 1;
  double vehicle_amplification = 1;
  double colour_range = 0;
  std::unique_ptr<Engine> engine;
  std::shared_ptr<const FontAtlas> font;
  SceneExtent extent;
  double size = 1;  // m, model diagonal
  double water_z = 0;
  double slab_thickness = 0.2;
  double min_member_size = 0;  // m, see the constructor
  std::vector<MemberDraw> members;
  std::vector<DeckLineGeometry> lines;
  // Deck slab grid: stations along X, lateral positions, row-major (station, lateral).
  std::vector<double> stations, laterals;
  /// Per station: 0 at an element end (or a deck end), 1 at an element's middle, 2 at its
  /// quarter points; and the distance along X to the nearest coarser station before it.
  std::vector<int> station_level;
  std::vector<double> station_spacing;
  std::vector<int> station_coarser;       // the coarser station before (its index), -1 for none
  std::vector<Eigen::Vector3d> deck_top;  // undeformed road surface points
  std::vector<fem::DeckPointWeights> deck_weights;

  void prepare_members();
  void link_chains();
  void prepare_deck();
  double line_z(const DeckLineGeometry& line, double x) const;
  double surface_z0(double x, double y) const;
  double deck_vertical(double x, double y, const Eigen::VectorXd& u) const;
  /// A member's run of triangles in the mesh's index list, with a sphere around it.
  struct MemberSpan {
    std::size_t begin = 0, end = 0;  // index positions
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;  // m
  };
  /// A camera as the level of detail sees it: where it is and how many pixels a
  /// radian spans (view height / (2 tan(fov / 2))).
  struct ViewScale {
    Eigen::Vector3d eye;
    double pixels_per_radian;
    Eigen::Matrix4d view_projection;  ///< world -> clip of the view's 3D area
    double half_width_px, half_height_px;
  };
  /// The view volume's six planes (a x + b y + c z + d >= 0 inside, unit normals), from a
  /// world -> clip matrix.
  using Frustum = std::array<Eigen::Vector4d, 6>;
  /// This frame's deformed member centrelines and deck points, shared by every view the
  /// frame is drawn in (the main view and the inset).
  void deform_members(const Eigen::VectorXd& u);
  void deform_deck(const Eigen::VectorXd& u);
  /// The members the frustum can see, with the sides and pieces `views` need.
  void add_members(Mesh& mesh, const std::vector<ViewScale>& views, const Frustum& frustum) const;
  /// The lateral band (m) inside this frame's drawn slab top at every station.
  std::pair<double, double> slab_band() const;
  /// Whether every view sees the box [lo, hi] (m) only through this frame's slab top
  /// (`band` from slab_band()).
  bool hidden_under_slab(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         const std::pair<double, double>& band,
                         const std::vector<ViewScale>& views) const;
  /// m, the lowest and highest point of this frame's drawn slab top over [x0, x1] (m) and
  /// the lateral columns [c0, c1].
  std::pair<double, double> top_z_range(double x0, double x1, int c0, int c1) const;
  void add_deck(Mesh& mesh, const std::vector<ViewScale>& views) const;
  /// The water plane (an open surface) and the approach roads with their embankments
  /// (closed solids).
  void add_water(Mesh& mesh) const;
  void add_approaches(Mesh& mesh) const;
  /// Everything a view draws of this frame's deformed shape (deform_* first): open surfaces,
  /// then from mesh.solid_begin the closed solids; without the probe marker.
  /// With `static_background` the water and the approaches are marked as the background
  /// (Mesh::background_end) that the engine may keep from one frame to the next.
  void add_scene(Mesh& mesh, const FrameState& frame, const std::vector<ViewScale>& views,
                 const Eigen::Matrix4d& view_projection, bool static_background) const;
  void add_vehicle(Mesh& mesh, const VehicleFrame& v, const Eigen::VectorXd& u) const;
  void add_probe(Mesh& mesh, const FrameState& frame, const Camera& camera);
  /// Where the overlays go (px): margins, the strip under the 3D view, the inset.
  struct Layout {
    float margin = 4, pad = 3;
    float strip_h = 0;                                         // 0 = no strip
    float inset_x = 0, inset_y = 0, inset_w = 0, inset_h = 0;  // inset_w 0 = none
  };
  Layout layout(const FrameState& frame) const;
  Camera camera_for(const std::string& preset, const FrameState& frame, double aspect) const;
  void add_colour_bar(std::vector<OverlayVertex>& out, float x0, float y0, float x1, float y1,
                      bool vertical) const;
  /// The strip; returns where in `out` its per-frame part (the cursor) begins.
  std::size_t add_strip(std::vector<OverlayVertex>& out, const FrameState& frame,
                        const Layout& l) const;
  void add_overlay(DrawList& list, const FrameState& frame, const Layout& l,
                   const Eigen::Matrix4f& view_projection) const;
  void check(const FrameState& frame) const;
  std::unique_ptr<Engine> inset_engine;  // the picture-in-picture, when asked for
  EnginePool* pool = nullptr;            // where the engines go back to, if anywhere
  EngineOptions engine_options, inset_options;
  double probe_head_z = 0;  // m, top of this frame's probe marker
  // This frame's deformed geometry (deform_members, deform_deck).
  std::vector<std::vector<Eigen::Vector3d>> member_centres, member_twists;
  std::vector<Eigen::Vector3d> deck_top_now, deck_bottom_now;
  std::vector<Colour> deck_colours_now;
  /// The station rows add_deck drew of the slab top in the view it was last called for
  /// (read by hidden_under_slab for the same view).
  mutable std::vector<int> drawn_rows;
  /// The inset's draw list for the frame last built (made by build() when an inset is
  /// drawn: has_inset), and the main view's for render() and draw(). Both are refilled
  /// in place frame after frame: fresh lists of this size (a few MB) would come from the
  /// worker thread's heap, which glibc gives back to the kernel and faults in zeroed again
  /// each frame.
  DrawList inset_list, frame_list;
  bool has_inset = false;
  /// Where submit() put the inset, for collect().
  int inset_x = 0, inset_y = 0;
};

Renderer::Renderer(const fem::Model& model, const fem::Deck& deck, RenderSettings settings,
                   double amplification, EnginePool* pool)
    : impl_(std::make_unique<Impl>()) {
  validate(settings);
  if (!std::isfinite(amplification) || amplification <= 0)
    throw InputError(
        {}, "render.amplification",
        fmt::format("the resolved amplification must be > 0, found {}", amplification));
  if (model.nodes.empty()) throw InputError({}, "model.nodes", "the model has no nodes to draw");
  if (deck.lines.empty()) throw InputError({}, "deck.lines", "the deck has no lines to draw");
  auto& m = *impl_;
  m.model = model;
  m.deck = deck;
  m.settings = std::move(settings);
  m.amplification = amplification;
  m.vehicle_amplification =
      m.settings.vehicle_amplification > 0 ? m.settings.vehicle_amplification : amplification;
  m.colour_range = m.settings.deck_colour_range_m;

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& n : model.nodes) {
    lo = lo.cwiseMin(n.position);
    hi = hi.cwiseMax(n.position);
  }
  m.size = std::max((hi - lo).norm(), 1.0);
  m.prepare_deck();
  m.extent.min = lo;
  m.extent.max = hi;
  m.extent.deck_x_start = deck.x_start;
  m.extent.deck_x_end = deck.x_end;
  m.extent.deck_width = deck.width;
  double y_sum = 0;
  for (const auto& l : deck.lines) y_sum += l.y;
  m.extent.deck_y = y_sum / static_cast<double>(deck.lines.size());
  m.extent.deck_z = m.surface_z0(0.5 * (deck.x_start + deck.x_end), m.extent.deck_y);
  // Include the slab edges in the framed box.
  m.extent.min.y() = std::min(m.extent.min.y(), m.extent.deck_y - 0.5 * deck.width);
  m.extent.max.y() = std::max(m.extent.max.y(), m.extent.deck_y + 0.5 * deck.width);
  m.extent.max.z() = std::max(m.extent.max.z(), m.extent.deck_z);
  m.water_z = lo.z() - std::max(0.02 * m.size, 0.5 * m.slab_thickness);
  m.extent.min.z() = m.water_z;
  // Members thinner than about a pixel and a half at the preset's viewing distance
  // flicker between samples and vanish; draw them at least this thick.
  {
    const double aspect = static_cast<double>(m.settings.width) / m.settings.height;
    const Camera c = make_camera(m.settings.camera, m.extent, aspect, std::nullopt);
    const double pixel = 2 * (c.eye - c.target).norm() *
                         std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180) / m.settings.height;
    m.min_member_size = 1.5 * pixel;
  }
  m.prepare_members();

  EngineOptions options{m.settings.width, m.settings.height, m.settings.msaa};
  m.pool = pool;
  m.engine_options = options;
  m.engine =
      pool ? pool->take(m.settings.backend, options) : make_engine(m.settings.backend, options);
  if (m.settings.inset) {
    const int iw = std::max(16, static_cast<int>(std::lround(0.3 * m.settings.width / 2)) * 2);
    const int ih = std::max(16, static_cast<int>(std::lround(iw * 9.0 / 16.0 / 2)) * 2);
    m.inset_options = {iw, ih, m.settings.msaa};
    m.inset_engine = pool ? pool->take(m.settings.backend, m.inset_options)
                          : make_engine(m.settings.backend, m.inset_options);
  }
  // Text scales with the frame height so overlays stay legible from thumbnails to HD.
  // (by the width too: a short, wide side-by-side panel keeps the text of a 16:9 frame).
  const double text_height = std::max<double>(m.settings.height, m.settings.width * 9.0 / 16.0);
  const int pixel_size = std::clamp(static_cast<int>(std::lround(text_height / 32.0)), 9, 48);
  auto make_font = [pixel_size]() -> std::shared_ptr<const void> {
    return std::make_shared<const FontAtlas>(font_file(), pixel_size);
  };
  m.font = pool ? std::static_pointer_cast<const FontAtlas>(
                      pool->shared(fmt::format("font {}", pixel_size), make_font))
                : std::static_pointer_cast<const FontAtlas>(make_font());
  m.engine->set_glyph_texture(m.font->texture());
}

Renderer::~Renderer() {
  auto& m = *impl_;
  if (m.pool == nullptr) return;
  m.pool->give(m.settings.backend, m.engine_options, std::move(m.engine));
  m.pool->give(m.settings.backend, m.inset_options, std::move(m.inset_engine));
}

void Renderer::Impl::prepare_deck() {
  const int node_count = static_cast<int>(model.nodes.size());
  for (const auto& line : deck.lines) {
    DeckLineGeometry g;
    g.y = line.y;
    for (int b : line.beams) {
      if (b < 0 || b >= static_cast<int>(model.beams.size()))
        throw InputError(
            {}, "deck.lines",
            fmt::format("deck line at y = {} m names beam {}, which does not exist", line.y, b));
      const auto& beam = model.beams[static_cast<std::size_t>(b)];
      if (beam.node_i < 0 || beam.node_i >= node_count || beam.node_j < 0 ||
          beam.node_j >= node_count)
        throw InputError({}, fmt::format("beams[{}]", b), "node index out of range");
      const double x0 = fem::beam_point(model, b, 0).x(), x1 = fem::beam_point(model, b, 1).x();
      g.pieces.push_back({std::min(x0, x1), std::max(x0, x1), b});
    }
    lines.push_back(std::move(g));
  }
  slab_thickness = std::clamp(0.02 * deck.width, 0.12, 0.35);

  // Stations: every deck-line element end, each element split in four (the
  // deflected shape is cubic within an element), plus the deck ends. Each keeps its level
  // (end, middle, quarter point) so that a frame can leave out what is below a pixel.
  std::vector<std::pair<double, int>> xs{{deck.x_start, 0}, {deck.x_end, 0}};
  for (const auto& piece : lines.front().pieces)
    for (int k = 0; k <= 4; ++k)
      xs.emplace_back(piece.x0 + (piece.x1 - piece.x0) * k / 4.0,
                      k % 4 == 0 ? 0 : (k == 2 ? 1 : 2));
  std::sort(xs.begin(), xs.end());
  for (const auto& [x, level] : xs) {
    if (x < deck.x_start - 1e-9 || x > deck.x_end + 1e-9) continue;
    const double xc = std::clamp(x, deck.x_start, deck.x_end);
    if (!stations.empty() && std::abs(xc - stations.back()) < 1e-6) {
      station_level.back() = std::min(station_level.back(), level);
      continue;
    }
    stations.push_back(xc);
    station_level.push_back(level);
  }
  for (std::size_t r = 0; r < stations.size(); ++r) {
    double spacing = 0;
    int coarser = -1;
    for (std::size_t q = r; q-- > 0;)
      if (station_level[q] < station_level[r]) {
        spacing = stations[r] - stations[q];
        coarser = static_cast<int>(q);
        break;
      }
    station_spacing.push_back(spacing);
    station_coarser.push_back(coarser);
  }
  // Lateral positions: the slab edges, each line, and midpoints between lines.
  double y_mid = 0;
  for (const auto& l : lines) y_mid += l.y;
  y_mid /= static_cast<double>(lines.size());
  const double half = 0.5 * std::max(deck.width, lines.back().y - lines.front().y);
  std::set<double> ys{y_mid - half, y_mid + half};
  for (std::size_t k = 0; k < lines.size(); ++k) {
    ys.insert(lines[k].y);
    if (k + 1 < lines.size()) ys.insert(0.5 * (lines[k].y + lines[k + 1].y));
  }
  for (double y : ys)
    if (y >= y_mid - half - 1e-9 && y <= y_mid + half + 1e-9) laterals.push_back(y);
  for (double x : stations) {
    for (double y : laterals) {
      deck_top.emplace_back(x, y, surface_z0(x, y));
      deck_weights.push_back(fem::deck_point_weights(model, deck, x, y));
    }
  }
}

double Renderer::Impl::line_z(const DeckLineGeometry& line, double x) const {
  const auto& pieces = line.pieces;
  if (pieces.empty()) return 0;
  const DeckLineGeometry::Piece* best = &pieces.front();
  if (x > pieces.back().x1) best = &pieces.back();
  for (const auto& p : pieces)
    if (x >= p.x0 && x <= p.x1) {
      best = &p;
      break;
    }
  const double len = best->x1 - best->x0;
  const double xi = len > 0 ? std::clamp((x - best->x0) / len, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d a = fem::beam_point(model, best->beam, 0),
                        b = fem::beam_point(model, best->beam, 1);
  const double t = a.x() <= b.x() ? xi : 1 - xi;
  return fem::beam_point(model, best->beam, t).z() + deck.surface_z_offset;
}

double Renderer::Impl::surface_z0(double x, double y) const {
  x = std::clamp(x, deck.x_start, deck.x_end);
  if (lines.size() == 1 || y <= lines.front().y) return line_z(lines.front(), x);
  if (y >= lines.back().y) return line_z(lines.back(), x);
  std::size_t k = 0;
  while (k + 2 < lines.size() && lines[k + 1].y < y) ++k;
  const double t = (y - lines[k].y) / (lines[k + 1].y - lines[k].y);
  return (1 - t) * line_z(lines[k], x) + t * line_z(lines[k + 1], x);
}

double Renderer::Impl::deck_vertical(double x, double y, const Eigen::VectorXd& u) const {
  if (u.size() == 0) return 0;
  const auto w = fem::deck_point_weights(model, deck, x, y);
  return w.on_deck ? fem::apply(w.vertical, u) : 0.0;
}

void Renderer::Impl::prepare_members() {
  std::set<int> deck_beams, deck_nodes;
  for (const auto& l : deck.lines)
    for (int b : l.beams) {
      deck_beams.insert(b);
      deck_nodes.insert(model.beams[static_cast<std::size_t>(b)].node_i);
      deck_nodes.insert(model.beams[static_cast<std::size_t>(b)].node_j);
    }
  const double min_size = min_member_size;
  const int node_count = static_cast<int>(model.nodes.size());
  const int section_count = static_cast<int>(model.sections.size());
  for (std::size_t b = 0; b < model.beams.size(); ++b) {
    const auto& beam = model.beams[b];
    if (beam.node_i < 0 || beam.node_i >= node_count || beam.node_j < 0 ||
        beam.node_j >= node_count || beam.section < 0 || beam.section >= section_count)
      throw InputError({}, fmt::format("beams[{}]", b), "node or section index out of range");
    const auto& section = model.sections[static_cast<std::size_t>(beam.section)];
    MemberDraw d;
    d.beam = static_cast<int>(b);
    d.orientation = beam.orientation;
    d.colour = member_colour(beam.group, section.shape, false);
    const bool on_deck = deck_beams.count(static_cast<int>(b)) > 0 ||
                         (deck_nodes.count(beam.node_i) > 0 && deck_nodes.count(beam.node_j) > 0);
    if (on_deck) {
      // Deck members sit under the slab: keep their tops below its underside so the
      // slab surface never fights with them.
      const auto& s = section.shape;
      if (is_tube(s.kind) || s.width <= 0 || s.height <= 0) continue;
      const double top = deck.surface_z_offset - slab_thickness - 0.01 * std::max(s.height, 0.1);
      const double bottom = -0.5 * s.height;
      const double t = std::min(0.5 * s.height, top);
      if (t - bottom <= 0.02) continue;
      d.profiles = {rectangle_profile(std::min(s.width, std::max(0.9 * deck.width, 0.01)),
                                      t - bottom, {0, 0.5 * (t + bottom)})};
      d.colour = is_tube(s.kind) ? d.colour : kConcreteColour;
      d.under_slab = true;
    } else {
      d.profiles = section_profiles(section, min_size, is_tube(section.shape.kind) ? 14 : 4);
      if (is_tube(section.shape.kind)) add_lods(d, section, min_size, 14);
    }
    // Straight members stay straight undeformed; four pieces follow the cubic
    // deflected shape within an element.
    constexpr int kPieces = 4;
    for (int k = 0; k <= kPieces; ++k) {
      const double xi = static_cast<double>(k) / kPieces;
      d.samples.push_back({fem::beam_point(model, static_cast<int>(b), xi),
                           fem::beam_point_interpolation(model, static_cast<int>(b), xi)});
    }
    members.push_back(std::move(d));
  }
  link_chains();
  for (std::size_t t = 0; t < model.trusses.size(); ++t) {
    const auto& truss = model.trusses[t];
    if (truss.node_i < 0 || truss.node_i >= node_count || truss.node_j < 0 ||
        truss.node_j >= node_count || truss.section < 0 || truss.section >= section_count)
      throw InputError({}, fmt::format("trusses[{}]", t), "node or section index out of range");
    const auto& section = model.sections[static_cast<std::size_t>(truss.section)];
    MemberDraw d;
    d.truss = true;
    d.node_i = truss.node_i;
    d.node_j = truss.node_j;
    d.colour = member_colour(truss.group, section.shape, true);
    fem::Section round = section;
    if (!is_tube(round.shape.kind) && (round.shape.width <= 0 || round.shape.height <= 0)) {
      round.shape.kind = fem::ShapeKind::kCircle;
      round.shape.diameter = section.area > 0 ? std::sqrt(4 * section.area / std::numbers::pi) : 0;
    }
    d.profiles = section_profiles(round, min_size, 8);
    if (round.shape.kind == fem::ShapeKind::kCircle || round.shape.kind == fem::ShapeKind::kTube)
      add_lods(d, round, min_size, 8);
    members.push_back(std::move(d));
  }
}

void Renderer::Impl::link_chains() {
  // Beams of one section meeting two at a node and nearly in line (a rib, a girder)
  // share the joint ring, so the tube shows no gap or seam at element ends.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>>
      at;  // (node, section) -> (member, end)
  for (std::size_t m = 0; m < members.size(); ++m) {
    if (members[m].truss) continue;
    const auto& beam = model.beams[static_cast<std::size_t>(members[m].beam)];
    at[{beam.node_i, beam.section}].push_back({static_cast<int>(m), 0});
    at[{beam.node_j, beam.section}].push_back({static_cast<int>(m), 1});
  }
  for (const auto& [key, ends] : at) {
    if (ends.size() != 2) continue;
    const auto [ma, ea] = ends[0];
    const auto [mb, eb] = ends[1];
    if (ma == mb) continue;
    auto& a = members[static_cast<std::size_t>(ma)];
    auto& b = members[static_cast<std::size_t>(mb)];
    // Direction of travel into the node along a, and out of it along b.
    auto axis = [](const MemberDraw& d) {
      return (d.samples.back().position - d.samples.front().position).normalized();
    };
    const Eigen::Vector3d into = ea == 1 ? axis(a) : Eigen::Vector3d(-axis(a));
    const Eigen::Vector3d out = eb == 0 ? axis(b) : Eigen::Vector3d(-axis(b));
    if (into.dot(out) < std::cos(0.25 * std::numbers::pi)) continue;  // a corner, not a chain
    if ((a.orientation.normalized() - b.orientation.normalized()).norm() > 1e-6 &&
        (a.orientation.normalized() + b.orientation.normalized()).norm() > 1e-6)
      continue;
    a.partner[ea] = mb;
    a.partner_starts_there[ea] = eb == 0;
    b.partner[eb] = ma;
    b.partner_starts_there[eb] = ea == 0;
  }
}

void Renderer::Impl::deform_members(const Eigen::VectorXd& u) {
  const bool deformed = u.size() > 0;
  const double a = amplification;
  // Deformed centrelines and amplified section rotations of every member.
  auto& centres = member_centres;
  auto& twists = member_twists;
  centres.resize(members.size());
  twists.resize(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const auto& d = members[m];
    centres[m].clear();
    twists[m].clear();
    if (d.truss) {
      for (int node : {d.node_i, d.node_j}) {
        Eigen::Vector3d p = model.nodes[static_cast<std::size_t>(node)].position;
        if (deformed)
          for (int c = 0; c < 3; ++c) p[c] += a * u[6 * node + c];
        centres[m].push_back(p);
        twists[m].push_back(Eigen::Vector3d::Zero());
      }
      continue;
    }
    for (const auto& s : d.samples) {
      Eigen::Vector3d p = s.position, theta = Eigen::Vector3d::Zero();
      if (deformed) {
        for (int c = 0; c < 3; ++c) {
          p[c] += a * fem::apply(s.weights.component[static_cast<std::size_t>(c)], u);
          theta[c] = a * fem::apply(s.weights.component[static_cast<std::size_t>(3 + c)], u);
        }
      }
      centres[m].push_back(p);
      twists[m].push_back(theta);
    }
  }
}

void Renderer::Impl::add_members(Mesh& mesh, const std::vector<ViewScale>& views,
                                 const Frustum& frustum) const {
  const auto& centres = member_centres;
  const auto& twists = member_twists;
  // Bounding spheres, and for round members the sides to draw: the fewest that keep the
  // outline within a quarter pixel of the circle in every view (a rib chord 400 m away
  // is a pixel wide and needs 6, not the 14 of a close-up).
  std::vector<int> sides(members.size(), 0);
  std::vector<double> px_per_m(members.size(), 0.0);  // the closest view's scale at the member
  std::vector<MemberSpan> bounds(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const auto& d = members[m];
    const auto& c = centres[m];
    Eigen::Vector3d lo = c.front(), hi = c.front();
    for (const auto& p : c) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    double profile_extent = 0;
    for (const auto& p : d.profiles)
      for (const auto& seg : p.segments)
        profile_extent = std::max({profile_extent, seg.a.norm(), seg.b.norm()});
    bounds[m].centre = 0.5 * (lo + hi);
    bounds[m].radius = 0.5 * (hi - lo).norm() + profile_extent;
    px_per_m[m] = views.empty() ? std::numeric_limits<double>::infinity() : 0.0;
    for (const auto& v : views) {
      const double distance = (v.eye - bounds[m].centre).norm() - bounds[m].radius;
      px_per_m[m] =
          std::max(px_per_m[m], distance > 1e-6 ? v.pixels_per_radian / distance
                                                : std::numeric_limits<double>::infinity());
    }
    if (d.lod_sides.empty()) continue;
    const int needed = sides_for(d.tube_radius * px_per_m[m], 0.25);
    sides[m] = d.lod_sides.back();
    for (int n : d.lod_sides)
      if (n >= needed) {
        sides[m] = n;
        break;
      }
  }
  // Pass 2: section frames (joint rings take the mean direction of both members) and sweeps.
  std::vector<Eigen::Vector3d> ys, zs;
  std::optional<std::pair<double, double>> band;  // slab_band(), when first needed
  std::vector<double> turns;                      // rad, per ring, for square tubes
  for (std::size_t m = 0; m < members.size(); ++m) {
    const auto& d = members[m];
    const auto& c = centres[m];
    const std::size_t n = c.size();
    // A member wholly outside the view volume makes no fragment: it is not swept at all
    // (a close-up sees a few members of thousands, and llvmpipe pays per triangle).
    if (!in_frustum(frustum, bounds[m].centre, bounds[m].radius)) continue;
    ys.clear();
    zs.clear();
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Vector3d tangent = (c[std::min(k + 1, n - 1)] - c[k == 0 ? 0 : k - 1]).normalized();
      const int end = k == 0 ? 0 : (k == n - 1 ? 1 : -1);
      if (end >= 0 && d.partner[end] >= 0) {
        const auto& pc = centres[static_cast<std::size_t>(d.partner[end])];
        // The partner's direction continuing ours through the shared node.
        const Eigen::Vector3d partner_dir = d.partner_starts_there[end]
                                                ? Eigen::Vector3d(pc[1] - pc[0])
                                                : Eigen::Vector3d(pc[pc.size() - 2] - pc.back());
        const Eigen::Vector3d along = end == 0 ? Eigen::Vector3d(-partner_dir) : partner_dir;
        tangent = (tangent + along.normalized()).normalized();
      }
      Eigen::Vector3d ref = d.truss ? Eigen::Vector3d::UnitZ() : d.orientation;
      // The amplified section rotation (small-rotation form) turns the section about its axis.
      ref += twists[m][k].cross(ref);
      Eigen::Vector3d z = ref - ref.dot(tangent) * tangent;
      if (z.norm() < 1e-6) {
        ref = std::abs(tangent.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
        z = ref - ref.dot(tangent) * tangent;
      }
      z.normalize();
      ys.push_back(z.cross(tangent));
      zs.push_back(z);
    }
    // Along the member, the pieces of the cubic deflected shape that the views can tell
    // from a straight line (quarter-pixel criterion as for the sides): the section frames
    // stay those of the five samples, so joint rings are unchanged.
    const std::vector<Eigen::Vector3d>*cs = &c, *yp = &ys, *zp = &zs;
    std::vector<Eigen::Vector3d> c_sub, y_sub, z_sub;
    if (n == 5) {
      auto off_chord = [&](std::size_t k, std::size_t a, std::size_t b) {
        const Eigen::Vector3d ab = c[b] - c[a];
        const double len2 = ab.squaredNorm();
        const Eigen::Vector3d ak = c[k] - c[a];
        const double t = len2 > 0 ? ak.dot(ab) / len2 : 0.0;
        return (ak - t * ab).norm() * px_per_m[m];
      };
      std::vector<std::size_t> keep;
      if (std::max({off_chord(1, 0, 4), off_chord(2, 0, 4), off_chord(3, 0, 4)}) < 0.25)
        keep = {0, 4};
      else if (std::max(off_chord(1, 0, 2), off_chord(3, 2, 4)) < 0.25)
        keep = {0, 2, 4};
      if (!keep.empty()) {
        for (std::size_t k : keep) {
          c_sub.push_back(c[k]);
          y_sub.push_back(ys[k]);
          z_sub.push_back(zs[k]);
        }
        cs = &c_sub, yp = &y_sub, zp = &z_sub;
      }
    }
    // Nor a deck member that the slab hides from every view: at 4x MSAA llvmpipe shades
    // every fragment a triangle covers, hidden or not (its early depth test per sample
    // does not skip the shader), so hidden triangles cost as much as seen ones. The box is
    // that of the drawn rings' corners.
    if (d.under_slab && !views.empty()) {
      if (!band) band = slab_band();
      Eigen::AlignedBox3d box;
      for (std::size_t k = 0; k < cs->size(); ++k)
        for (const auto& p : d.profiles)
          for (const auto& seg : p.segments)
            box.extend((*cs)[k] + seg.a.x() * (*yp)[k] + seg.a.y() * (*zp)[k]);
      if (hidden_under_slab(box.min(), box.max(), *band, views)) continue;
    }
    // A joint ring is shared only with a partner drawn with as many sides; else both
    // ends are capped (the step between the two outlines is under a quarter pixel).
    bool cap[2];
    for (int e = 0; e < 2; ++e)
      cap[e] = d.partner[e] < 0 || sides[static_cast<std::size_t>(d.partner[e])] != sides[m];
    const auto level =
        std::find(d.lod_sides.begin(), d.lod_sides.end(), sides[m]) - d.lod_sides.begin();
    const auto& profiles = d.lod_sides.empty() || static_cast<std::size_t>(level) >= d.lods.size()
                               ? d.profiles
                               : d.lods[static_cast<std::size_t>(level)];
    if (sides[m] == 4 && !views.empty()) {
      // A square stays within a quarter pixel of the circle, but seen face-on it is
      // narrower by up to 2 (1 - cos 45 deg) r: turned at each ring so that a corner points
      // at the closest view, its outline spans the circle's whole 2 r and its two visible
      // faces shade like the tube's near half. The angle depends only on the ring's centre
      // and frame, which a partner sharing the ring has too: no crack at the joint.
      turns.clear();
      for (std::size_t k = 0; k < cs->size(); ++k) {
        const Eigen::Vector3d to_eye = views.front().eye - (*cs)[k];
        turns.push_back(std::atan2(to_eye.dot((*zp)[k]), to_eye.dot((*yp)[k])));
      }
      for (const auto& p : profiles)
        add_sweep(mesh, *cs, *yp, *zp, p, d.colour, cap[0], cap[1], &turns);
      continue;
    }
    for (const auto& p : profiles) add_sweep(mesh, *cs, *yp, *zp, p, d.colour, cap[0], cap[1]);
  }
}

std::pair<double, double> Renderer::Impl::top_z_range(double x0, double x1, int c0, int c1) const {
  // The drawn top is a triangulated height field over the rows add_deck kept (drawn_rows,
  // always the first and last): over [x0, x1] its height lies between the extremes of
  // the full rows from the kept row at or before x0 to the one at or after x1.
  const int rows = static_cast<int>(stations.size()), cols = static_cast<int>(laterals.size());
  int r0 = 0, r1 = rows - 1;
  for (int r : drawn_rows) {
    if (stations[static_cast<std::size_t>(r)] <= x0) r0 = r;
    if (stations[static_cast<std::size_t>(r)] >= x1) {
      r1 = r;
      break;
    }
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int r = r0; r <= r1; ++r)
    for (int c = std::max(c0, 0); c <= std::min(c1, cols - 1); ++c) {
      const double z = deck_top_now[static_cast<std::size_t>(r * cols + c)].z();
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  return {lo, hi};
}

std::pair<double, double> Renderer::Impl::slab_band() const {
  const int rows = static_cast<int>(stations.size()), cols = static_cast<int>(laterals.size());
  double y_lo = -std::numeric_limits<double>::infinity(), y_hi = -y_lo;
  if (deck_top_now.size() != static_cast<std::size_t>(rows * cols) || cols < 2) return {0, 0};
  for (int r = 0; r < rows; ++r) {
    y_lo = std::max(y_lo, deck_top_now[static_cast<std::size_t>(r * cols)].y());
    y_hi = std::min(y_hi, deck_top_now[static_cast<std::size_t>(r * cols + cols - 1)].y());
  }
  return {y_lo, y_hi};
}

bool Renderer::Impl::hidden_under_slab(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                       const std::pair<double, double>& band,
                                       const std::vector<ViewScale>& views) const {
  // A sufficient test. The slab's drawn top is a continuous, opaque height field over the
  // deck. Take the lateral band [y_lo, y_hi] that lies inside it at every station. A point
  // P of the box inside the band and below the top, seen from an eye E over the band and
  // above the top, is hidden (the segment E-P stays over the slab). Seen from beside the
  // band, it is hidden when the segment E-P crosses the band's near edge (y = y_lo or y_hi) at a
  // point Q of the deck's length that is above the top: from Q to P the segment stays over
  // the slab and goes from above its top to below it, so it meets the top first. Each
  // condition is a half-space in P (Q's coordinates are linear over a common positive
  // denominator), so the box passes when its eight corners do. A margin of 5 cm covers
  // depth-buffer rounding at a few hundred metres; the hidden triangles then fail every
  // sample's depth test, and the picture keeps its bytes.
  constexpr double kMargin = 0.05;
  const int cols = static_cast<int>(laterals.size());
  const auto [y_lo, y_hi] = band;
  if (views.empty() || !(y_lo < y_hi)) return false;
  const double x_start = stations.front(), x_end = stations.back();
  if (lo.y() <= y_lo || hi.y() >= y_hi || lo.x() <= x_start || hi.x() >= x_end) return false;
  const auto [top_min, top_max] = top_z_range(lo.x(), hi.x(), 0, cols - 1);
  (void)top_max;
  if (hi.z() >= top_min - kMargin) return false;
  for (const auto& view : views) {
    const Eigen::Vector3d& e = view.eye;
    double y_edge = 0;
    int c0 = 0, c1 = 0;  // the columns on either side of the near edge
    if (e.y() < y_lo) {
      y_edge = y_lo, c0 = 0, c1 = 1;
    } else if (e.y() > y_hi) {
      y_edge = y_hi, c0 = cols - 2, c1 = cols - 1;
    } else {
      // An eye over the band sees the box through the top when it is above the top where
      // it stands: the segment then runs over the slab from above its top to below it.
      if (e.x() <= x_start || e.x() >= x_end) return false;
      if (e.z() <= top_z_range(e.x(), e.x(), 0, cols - 1).second + kMargin) return false;
      continue;
    }
    double qx_min = std::numeric_limits<double>::infinity(), qx_max = -qx_min;
    double qz_min = qx_min;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                              (k & 4) ? hi.z() : lo.z());
      const double t = (y_edge - e.y()) / (p.y() - e.y());
      const Eigen::Vector3d q = e + t * (p - e);
      qx_min = std::min(qx_min, q.x());
      qx_max = std::max(qx_max, q.x());
      qz_min = std::min(qz_min, q.z());
    }
    if (qx_min <= x_start || qx_max >= x_end) return false;
    if (qz_min <= top_z_range(qx_min, qx_max, c0, c1).second + kMargin) return false;
  }
  return true;
}

void Renderer::Impl::deform_deck(const Eigen::VectorXd& u) {
  std::vector<double> w(deck_top.size(), 0.0), v(deck_top.size(), 0.0);
  double largest = 0;
  if (u.size() > 0) {
    for (std::size_t k = 0; k < deck_top.size(); ++k) {
      if (!deck_weights[k].on_deck) continue;
      w[k] = fem::apply(deck_weights[k].vertical, u);
      v[k] = fem::apply(deck_weights[k].lateral, u);
      largest = std::max(largest, std::abs(w[k]));
    }
  }
  if (colour_range <= 0 && largest > 0) colour_range = largest;
  const double range = colour_range > 0 ? colour_range : 1e-3;
  auto& top = deck_top_now;
  auto& bottom = deck_bottom_now;
  auto& colours = deck_colours_now;
  top.resize(deck_top.size());
  bottom.resize(deck_top.size());
  colours.resize(deck_top.size());
  for (std::size_t k = 0; k < deck_top.size(); ++k) {
    top[k] = deck_top[k] + amplification * Eigen::Vector3d(0, v[k], w[k]);
    bottom[k] = top[k] - Eigen::Vector3d(0, 0, slab_thickness);
    const Rgb c = diverging_colour(w[k], range);
    colours[k] = rgba(c[0], c[1], c[2], 0.15);
  }
}

void Renderer::Impl::add_deck(Mesh& mesh, const std::vector<ViewScale>& views) const {
  const int rows = static_cast<int>(stations.size()), cols = static_cast<int>(laterals.size());
  const auto& top = deck_top_now;
  const auto& bottom = deck_bottom_now;
  const auto& colours = deck_colours_now;
  // The rows drawn: every element end, and the middles and quarter points where they are
  // at least kDeckRowPixels from the coarser station before them in the closest view. The
  // wide shot sees the 400 m arch deck at about 2 px/m, so its 0.25 m quarter points are
  // half a pixel apart and would only add triangles (llvmpipe pays per triangle, and more
  // so with MSAA); a close-up near the truck keeps all of them. Left out, a row's shape
  // and colour are the linear blend of its neighbours: the cubic's departure from its
  // chord over an element (about 1 m) at x1000 is a fraction of a millimetre.
  // The distance is measured on the screen, between the two rows' middles as projected:
  // a view along the deck (the truck close-up) sees rows foreshortened, a few 0.25 m steps
  // within a pixel, where the distance from the eye alone would keep them all. Where a row
  // cannot be projected (at or behind the eye) it is kept.
  constexpr double kDeckRowPixels = 2.5;
  auto screen_px = [](const ViewScale& view, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector4d ca = view.view_projection * a.homogeneous();
    const Eigen::Vector4d cb = view.view_projection * b.homogeneous();
    if (ca.w() <= 1e-6 || cb.w() <= 1e-6) return std::numeric_limits<double>::infinity();
    const double dx = (ca.x() / ca.w() - cb.x() / cb.w()) * view.half_width_px;
    const double dy = (ca.y() / ca.w() - cb.y() / cb.w()) * view.half_height_px;
    return std::hypot(dx, dy);
  };
  // Element ends too are left out where they come closer than kDeckRowPixels to the row
  // kept before them (the wide shot's 1 m elements are about 2 px apart; the close-up sees
  // the far deck's element ends a fraction of a pixel apart): over a few metres the
  // amplified deflection departs from its chord by millimetres (a 3.4 m sag over the
  // 148 m span: L^2 A (pi / S)^2 / 8 = 5 mm over L = 5 m), and its colour as little.
  // The deck's ends are always kept.
  std::vector<int>& drawn = drawn_rows;
  drawn.clear();
  drawn.reserve(stations.size());
  for (int r = 0; r < rows; ++r) {
    const auto sr = static_cast<std::size_t>(r);
    bool keep = station_level[sr] == 0 || views.empty() || station_coarser[sr] < 0;
    if (keep && !views.empty() && !drawn.empty() && r + 1 < rows) {
      const Eigen::Vector3d& p = top[static_cast<std::size_t>(r * cols + cols / 2)];
      const Eigen::Vector3d& q = top[static_cast<std::size_t>(drawn.back() * cols + cols / 2)];
      double px = 0;
      for (const auto& view : views) px = std::max(px, screen_px(view, p, q));
      keep = px >= kDeckRowPixels;
    } else if (!keep) {
      const Eigen::Vector3d& p = top[static_cast<std::size_t>(r * cols + cols / 2)];
      const Eigen::Vector3d& q =
          top[static_cast<std::size_t>(station_coarser[sr] * cols + cols / 2)];
      double px = 0;
      for (const auto& view : views) px = std::max(px, screen_px(view, p, q));
      keep = px >= kDeckRowPixels;
    }
    if (keep) drawn.push_back(r);
  }
  {
    std::vector<Eigen::Vector3d> grid;
    std::vector<Colour> grid_colours;
    grid.reserve(drawn.size() * static_cast<std::size_t>(cols));
    grid_colours.reserve(grid.capacity());
    for (int r : drawn)
      for (int c = 0; c < cols; ++c) {
        grid.push_back(top[static_cast<std::size_t>(r * cols + c)]);
        grid_colours.push_back(colours[static_cast<std::size_t>(r * cols + c)]);
      }
    add_grid(mesh, static_cast<int>(drawn.size()), cols, grid, grid_colours);
  }
  // The underside is grey and mostly hidden: every fourth station (the deck elements'
  // ends, see prepare_deck) is enough for it, and saves a quarter of the frame's triangles.
  // A face of it is seen only from below its own plane (the slab is closed: a ray from
  // above meets the top or an edge first). In a wide shot from above no face is, and the
  // strips between stations that no view can see are left out (a sixth of the triangles).
  {
    std::vector<int> under_rows;
    for (int r = 0; r < rows; ++r)
      if (r % 4 == 0 || r == rows - 1) under_rows.push_back(r);
    auto at = [&](int r, int c) -> const Eigen::Vector3d& {
      return bottom[static_cast<std::size_t>(r * cols + c)];
    };
    // Whether some view is below the plane of a triangle of the strip from row r0 to r1,
    // as add_grid cuts it; the underside's outward normals point down.
    auto seen = [&](int r0, int r1) {
      if (views.empty()) return true;
      auto below = [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& p2) {
        Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
        if (n.z() > 0) n = -n;
        for (const auto& view : views)
          if ((view.eye - p0).dot(n) > -1e-9 * n.norm()) return true;
        return false;
      };
      for (int c = 0; c + 1 < cols; ++c)
        if (below(at(r0, c), at(r0, c + 1), at(r1, c + 1)) ||
            below(at(r0, c), at(r1, c + 1), at(r1, c)))
          return true;
      return false;
    };
    std::vector<Eigen::Vector3d> under;
    int under_count = 0;
    auto flush = [&] {
      if (under_count >= 2)
        add_grid(mesh, under_count, cols, under,
                 std::vector<Colour>(under.size(), kSlabSideColour));
      under.clear();
      under_count = 0;
    };
    for (std::size_t k = 0; k + 1 < under_rows.size(); ++k) {
      if (!seen(under_rows[k], under_rows[k + 1])) {
        flush();
        continue;
      }
      for (int r : {under_rows[k], under_rows[k + 1]}) {
        if (r == under_rows[k] && under_count > 0) continue;  // shared with the strip before
        for (int c = 0; c < cols; ++c) under.push_back(at(r, c));
        ++under_count;
      }
    }
    flush();
  }
  // Slab edges (sides and ends) close the surface into a thin plate.
  for (std::size_t k = 0; k + 1 < drawn.size(); ++k)
    for (int c : {0, cols - 1}) {
      const auto i0 = static_cast<std::size_t>(drawn[k] * cols + c),
                 i1 = static_cast<std::size_t>(drawn[k + 1] * cols + c);
      add_quad(mesh, {top[i0], top[i1], bottom[i1], bottom[i0]}, kSlabSideColour);
    }
  for (int r : {0, rows - 1})
    for (int c = 0; c + 1 < cols; ++c) {
      const auto i0 = static_cast<std::size_t>(r * cols + c),
                 i1 = static_cast<std::size_t>(r * cols + c + 1);
      add_quad(mesh, {top[i0], top[i1], bottom[i1], bottom[i0]}, kSlabSideColour);
    }
}

void Renderer::Impl::add_scene(Mesh& mesh, const FrameState& frame,
                               const std::vector<ViewScale>& views,
                               const Eigen::Matrix4d& view_projection,
                               bool static_background) const {
  add_water(mesh);
  add_approaches(mesh);
  if (static_background) mesh.background_end = mesh.indices.size();
  add_deck(mesh, views);
  mesh.solid_begin = mesh.indices.size();
  add_members(mesh, views, frustum_planes(view_projection));
  for (const auto& v : frame.vehicles) add_vehicle(mesh, v, frame.bridge_displacement);
}

void Renderer::Impl::add_water(Mesh& mesh) const {
  // Water plane reaching three model sizes around the bridge (hidden in haze).
  const Eigen::Vector3d c = 0.5 * (extent.min + extent.max);
  const double r = 3 * size;
  add_quad(mesh,
           {Eigen::Vector3d(c.x() - r, c.y() - r, water_z),
            Eigen::Vector3d(c.x() + r, c.y() - r, water_z),
            Eigen::Vector3d(c.x() + r, c.y() + r, water_z),
            Eigen::Vector3d(c.x() - r, c.y() + r, water_z)},
           kWaterColour);
}

void Renderer::Impl::add_approaches(Mesh& mesh) const {
  // Approach roads at both deck ends, so vehicles have somewhere to come from.
  const double length = std::clamp(0.1 * (deck.x_end - deck.x_start), 5.0, 60.0);
  const double half = 0.5 * std::max(deck.width, 1.0);
  for (int end = 0; end < 2; ++end) {
    const double x0 = end == 0 ? deck.x_start - length : deck.x_end;
    const double x1 = end == 0 ? deck.x_start : deck.x_end + length;
    const double z = surface_z0(end == 0 ? deck.x_start : deck.x_end, extent.deck_y) - 0.002 * size;
    const double y = extent.deck_y;
    std::vector<Eigen::Vector3d> centres{{x0, y, z - 0.5 * slab_thickness},
                                         {x1, y, z - 0.5 * slab_thickness}};
    std::vector<Eigen::Vector3d> ys(2, Eigen::Vector3d::UnitY()), zs(2, Eigen::Vector3d::UnitZ());
    add_sweep(mesh, centres, ys, zs, rectangle_profile(2 * half, slab_thickness), kRoadColour,
              true);
    // Embankment down to the water, so the road does not float.
    const double depth = z - slab_thickness - water_z;
    if (depth > 0) {
      std::vector<Eigen::Vector3d> bank{{x0, y, z - slab_thickness - 0.5 * depth},
                                        {x1, y, z - slab_thickness - 0.5 * depth}};
      add_sweep(mesh, bank, ys, zs, rectangle_profile(2 * half, depth), kConcreteColour, true);
    }
  }
}

void Renderer::Impl::add_vehicle(Mesh& mesh, const VehicleFrame& vf,
                                 const Eigen::VectorXd& u) const {
  const auto& vm = *vf.model;
  const double dir = vf.direction < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d D = Eigen::Vector3d(dir, dir, 1).asDiagonal();  // vehicle -> global axes
  const bool moving = vf.assembled != nullptr && vf.dofs.size() > 0;
  auto to_global = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d g = vf.reference_position + D * p;
    return g;
  };

  for (std::size_t b = 0; b < vm.bodies.size(); ++b) {
    const auto& body = vm.bodies[b];
    Eigen::Vector3d t = Eigen::Vector3d::Zero(), theta = Eigen::Vector3d::Zero();
    if (moving) {
      auto disp = [&](const Eigen::Vector3d& p) {
        return vehicle::body_point_displacement(vm, *vf.assembled, static_cast<int>(b), p, vf.dofs);
      };
      t = disp(body.centre);
      // Rotation vector from the motion of points one metre either side of the centre
      // (small rotations: displacement = theta x r).
      const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY();
      const Eigen::Vector3d dx = 0.5 * (disp(body.centre + ex) - disp(body.centre - ex));
      const Eigen::Vector3d dy = 0.5 * (disp(body.centre + ey) - disp(body.centre - ey));
      theta = Eigen::Vector3d(dy.z(), -dx.z(), dx.y());
    }
    const Eigen::Vector3d centre0 = to_global(body.centre);
    // Follow the deck with the bridge factor, move relative to it with the vehicle factor.
    const double w_deck = deck_vertical(centre0.x(), centre0.y(), u);
    Eigen::Vector3d shift = vehicle_amplification * (D * t);
    shift.z() = amplification * w_deck + vehicle_amplification * (t.z() - w_deck);
    const Eigen::Vector3d theta_g = vehicle_amplification * (D * theta);
    const Eigen::Matrix3d Q =
        (theta_g.norm() > 0
             ? Eigen::AngleAxisd(theta_g.norm(), theta_g.normalized()).toRotationMatrix()
             : Eigen::Matrix3d::Identity()) *
        D;
    const Eigen::Vector3d c = centre0 + shift;
    const Eigen::Vector3d half_x = 0.5 * body.size.x() * Q.col(0);
    add_sweep(mesh, {c - half_x, c + half_x}, {Q.col(1), Q.col(1)}, {Q.col(2), Q.col(2)},
              rectangle_profile(body.size.y(), body.size.z()), b == 0 ? kBodyColour : kPartColour,
              true);
  }
  for (const auto& tyre : vm.tyres) {
    const Eigen::Vector3d contact =
        to_global(Eigen::Vector3d(tyre.position.x(), tyre.position.y(), 0));
    const double z = surface_z0(contact.x(), contact.y()) +
                     amplification * deck_vertical(contact.x(), contact.y(), u);
    const Eigen::Vector3d axle(contact.x(), contact.y(), z + tyre.radius);
    const Eigen::Vector3d side = Eigen::Vector3d::UnitY();
    const std::vector<Eigen::Vector3d> ys(2, Eigen::Vector3d::UnitX()),
        zs(2, Eigen::Vector3d::UnitZ());
    const double hw = 0.5 * tyre.width;
    add_sweep(mesh, {axle - hw * side, axle + hw * side}, ys, zs, circle_profile(tyre.radius, 20),
              kTyreColour, true);
    const double hub = hw + std::max(0.02, 0.05 * tyre.width);
    add_sweep(mesh, {axle - hub * side, axle + hub * side}, ys, zs,
              circle_profile(0.5 * tyre.radius, 12), kHubColour, true);
  }
}

namespace {

void add_triangle(std::vector<OverlayVertex>& out, const Eigen::Vector2f& a,
                  const Eigen::Vector2f& b, const Eigen::Vector2f& c, const float colour[4]) {
  for (const auto* p : {&a, &b, &c})
    out.push_back({p->x(), p->y(), -1, 0, {colour[0], colour[1], colour[2], colour[3]}});
}

/// Millimetres for a colour bar or axis label, with a true minus sign and an explicit plus.
std::string format_mm(double value_m) {
  const double mm = 1e3 * value_m;
  if (std::abs(mm) < 1e-9) return "0";
  std::string s = fmt::format("{:+.3g}", mm);
  if (s[0] == '-') s = "\u2212" + s.substr(1);
  return s;
}

/// Greedy word wrap into at most `max_lines` lines of `max_w` px; the last line is cut
/// with an ellipsis when the text does not fit.
std::vector<std::string> wrap_text(const FontAtlas& font, const std::string& text, float max_w,
                                   int max_lines) {
  std::vector<std::string> words;
  {
    std::string w;
    for (char c : text) {
      if (c == ' ') {
        if (!w.empty()) words.push_back(w);
        w.clear();
      } else {
        w += c;
      }
    }
    if (!w.empty()) words.push_back(w);
  }
  std::vector<std::string> lines;
  std::string cur;
  std::size_t k = 0;
  for (; k < words.size(); ++k) {
    const std::string trial = cur.empty() ? words[k] : cur + " " + words[k];
    if (font.text_width(trial) <= max_w || cur.empty()) {
      cur = trial;
      continue;
    }
    if (static_cast<int>(lines.size()) + 1 == max_lines) break;
    lines.push_back(cur);
    cur = words[k];
  }
  bool cut = k < words.size();
  for (; k < words.size(); ++k) cur += " " + words[k];
  if (cut || font.text_width(cur) > max_w) {
    std::u32string t = decode_utf8(cur);
    while (!t.empty() && font.text_width(encode_utf8(t) + "\u2026") > max_w) t.pop_back();
    while (!t.empty() && t.back() == U' ') t.pop_back();
    cur = encode_utf8(t) + "\u2026";
  }
  lines.push_back(cur);
  return lines;
}

/// Colour-bar values: the ends, zero, and the halves when there is room.
std::vector<double> bar_values(double range, bool room_for_halves) {
  if (room_for_halves) return {range, 0.5 * range, 0, -0.5 * range, -range};
  return {range, 0, -range};
}

const float kWhite[4] = {1, 1, 1, 1};
const float kSoft[4] = {0.86f, 0.90f, 0.95f, 1};
const float kPanel[4] = {0.05f, 0.07f, 0.10f, 0.62f};
const float kTick[4] = {1, 1, 1, 0.9f};
const float kCursor[4] = {1.0f, 0.84f, 0.20f, 1};
const float kProbe[4] = {0.20f, 0.95f, 0.45f, 1};
// Curve colours: this case, then the others (side by side).
const float kCurves[3][4] = {{1, 1, 1, 1}, {0.45f, 0.80f, 1.0f, 1}, {1.0f, 0.60f, 0.35f, 1}};

}  // namespace

Renderer::Impl::Layout Renderer::Impl::layout(const FrameState& frame) const {
  Layout l;
  const float W = static_cast<float>(settings.width), H = static_cast<float>(settings.height);
  const float line = static_cast<float>(font->line_height());
  l.margin = std::max(4.0f, std::round(0.012f * std::max(W, H * 16 / 9)));
  l.pad = std::max(3.0f, std::round(0.3f * line));
  if (settings.strip && frame.traces && !frame.traces->empty())
    l.strip_h = settings.strip_height_px > 0 ? static_cast<float>(settings.strip_height_px)
                                             : std::round(std::max(4.2f * line, 0.2f * H));
  if (settings.inset && !frame.vehicles.empty()) {
    l.inset_w = std::round(0.3f * W / 2) * 2;
    l.inset_h = std::round(l.inset_w * 9 / 16 / 2) * 2;
    l.inset_x = W - l.margin - l.inset_w;
    l.inset_y = l.margin;
  }
  return l;
}

void Renderer::Impl::add_colour_bar(std::vector<OverlayVertex>& out, float x0, float y0, float x1,
                                    float y1, bool vertical) const {
  constexpr int kSteps = 32;
  for (int k = 0; k < kSteps; ++k) {
    const float a = static_cast<float>(k) / kSteps, b = static_cast<float>(k + 1) / kSteps;
    // Vertical: warm (positive, up) at the top; horizontal: cool (negative) at the left.
    const Rgb c = vertical ? cool_warm(1.0 - (k + 0.5) / kSteps) : cool_warm((k + 0.5) / kSteps);
    const float colour[4] = {static_cast<float>(c[0]), static_cast<float>(c[1]),
                             static_cast<float>(c[2]), 1};
    if (vertical)
      add_rectangle(out, x0, y0 + (y1 - y0) * a, x1, y0 + (y1 - y0) * b, colour);
    else
      add_rectangle(out, x0 + (x1 - x0) * a, y0, x0 + (x1 - x0) * b, y1, colour);
  }
}

std::size_t Renderer::Impl::add_strip(std::vector<OverlayVertex>& out, const FrameState& frame,
                                      const Layout& l) const {
  const float W = static_cast<float>(settings.width), H = static_cast<float>(settings.height);
  const float line = static_cast<float>(font->line_height());
  const float asc = static_cast<float>(font->ascender());
  const double range = colour_range > 0 ? colour_range : 1e-3;
  const auto& traces = *frame.traces;
  const float top = H - l.strip_h;
  // Opaque, so the 3D view is not drawn under it (DrawList::scene_rows): the colour is
  // what the earlier 92 % panel over the water made, (12, 19, 26) of 255.
  const float panel[4] = {12 / 255.0f, 19 / 255.0f, 26 / 255.0f, 1};
  add_rectangle(out, 0, top, W, H, panel);
  // Caption line, then the plot; the colour bar is the plot's vertical axis, so a colour
  // on the deck and a height on the curve read off the same scale.
  const std::string caption =
      fmt::format("deck w at {} (mm)", frame.probe_name.empty() ? "the probe" : frame.probe_name);
  font->add_text(out, caption, l.margin, top + l.pad + asc, kWhite);
  const float plot_y0 = top + l.pad + 1.25f * line;
  const float plot_y1 = H - l.pad - 1.1f * line;  // room for the time labels
  const bool halves = plot_y1 - plot_y0 >= 3.2f * line;
  const auto values = bar_values(range, halves);
  float label_w = 0;
  for (double v : values) label_w = std::max(label_w, font->text_width(format_mm(v)));
  const float bar_w = std::max(5.0f, std::round(0.35f * line));
  const float label_x1 = l.margin + label_w;     // labels right-aligned here
  const float tick_x0 = label_x1 + 0.4f * line;  // a clear gap before the tick
  const float bar_x0 = tick_x0 + 0.3f * line, bar_x1 = bar_x0 + bar_w;
  auto y_of = [&](double v) {
    const double t = std::clamp(v / range, -1.0, 1.0);
    return static_cast<float>(0.5 * (plot_y0 + plot_y1) - 0.5 * t * (plot_y1 - plot_y0));
  };
  add_colour_bar(out, bar_x0, plot_y0, bar_x1, plot_y1, true);
  for (double v : values) {
    const float y = y_of(v);
    add_rectangle(out, tick_x0, y - 0.5f, bar_x0, y + 0.5f, kTick);
    const std::string s = format_mm(v);
    font->add_text(out, s, label_x1 - font->text_width(s), y + 0.35f * asc, kSoft);
  }
  const float px0 = bar_x1 + 0.6f * line, px1 = W - l.margin;
  const float grid[4] = {1, 1, 1, 0.18f};
  for (double v : values) add_rectangle(out, px0, y_of(v) - 0.5f, px1, y_of(v) + 0.5f, grid);
  const auto& first = traces.front();
  if (first.time_s.size() < 2 || px1 - px0 < 8) return out.size();
  const double t0 = first.time_s.front(), t1 = first.time_s.back();
  auto x_of = [&](double t) {
    return static_cast<float>(px0 + (px1 - px0) * std::clamp((t - t0) / (t1 - t0), 0.0, 1.0));
  };
  // Time ticks every 1, 2, 5, 10 ... s, about one per 6 label widths.
  const double per_px = (t1 - t0) / (px1 - px0);
  const double want = per_px * 5 * font->text_width("00 s");
  double step = std::pow(10.0, std::ceil(std::log10(std::max(want, 1e-3))));
  if (step / 5 >= want)
    step /= 5;
  else if (step / 2 >= want)
    step /= 2;
  for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
    const float x = x_of(t);
    add_rectangle(out, x - 0.5f, plot_y1, x + 0.5f, plot_y1 + 3, kTick);
    const std::string s = fmt::format("{:g} s", t);
    const float w = font->text_width(s);
    font->add_text(out, s, std::clamp(x - 0.5f * w, px0, px1 - w), plot_y1 + 3 + asc, kSoft);
  }
  // Each curve as a min/max envelope per pixel column, joined to the previous column, so a
  // history of any length costs one rectangle per column.
  for (std::size_t c = traces.size(); c-- > 0;) {
    const auto& tr = traces[c];
    const float* colour = kCurves[std::min<std::size_t>(c, 2)];
    const int columns = static_cast<int>(px1 - px0);
    std::size_t i = 0;
    float last = std::numeric_limits<float>::quiet_NaN();
    for (int col = 0; col < columns; ++col) {
      const double ta = t0 + (t1 - t0) * col / columns, tb = t0 + (t1 - t0) * (col + 1) / columns;
      float lo = std::numeric_limits<float>::max(), hi = -lo;
      while (i < tr.time_s.size() && tr.time_s[i] < tb) {
        if (tr.time_s[i] >= ta) {
          const float y = y_of(tr.deflection_m[i]);
          lo = std::min(lo, y);
          hi = std::max(hi, y);
        }
        ++i;
      }
      if (lo > hi) continue;
      if (!std::isnan(last)) lo = std::min(lo, last), hi = std::max(hi, last);
      last = 0.5f * (lo + hi);
      const float x = px0 + static_cast<float>(col);
      add_rectangle(out, x, lo - 0.6f, x + 1.2f, hi + 0.6f, colour);
    }
  }
  // Legend for several curves, at the right of the caption line.
  if (traces.size() > 1) {
    float x = px1;
    for (std::size_t c = traces.size(); c-- > 0;) {
      const std::string s = traces[c].label;
      x -= font->text_width(s);
      font->add_text(out, s, x, top + l.pad + asc, kCurves[std::min<std::size_t>(c, 2)]);
      x -= 1.2f * line;
      add_rectangle(out, x + 0.2f * line, top + l.pad + 0.55f * asc - 1, x + 0.9f * line,
                    top + l.pad + 0.55f * asc + 1, kCurves[std::min<std::size_t>(c, 2)]);
      x -= 0.6f * line;
    }
  }
  // The cursor, with the value of each curve now.
  const std::size_t per_frame = out.size();
  const float xc = x_of(frame.time_s);
  add_rectangle(out, xc - 1, plot_y0, xc + 1, plot_y1, kCursor);
  for (const auto& tr : traces) {
    if (tr.time_s.empty()) continue;
    const auto it = std::lower_bound(tr.time_s.begin(), tr.time_s.end(), frame.time_s);
    const std::size_t k = std::min<std::size_t>(it - tr.time_s.begin(), tr.time_s.size() - 1);
    const float y = y_of(tr.deflection_m[k]);
    add_rectangle(out, xc - 3, y - 3, xc + 3, y + 3, kCursor);
  }
  return per_frame;
}

void Renderer::Impl::add_overlay(DrawList& list, const FrameState& frame, const Layout& l,
                                 const Eigen::Matrix4f& view_projection) const {
  auto& out = list.overlay;
  const float W = static_cast<float>(settings.width), H = static_cast<float>(settings.height);
  const float line = static_cast<float>(font->line_height());
  const float asc = static_cast<float>(font->ascender());
  const float margin = l.margin, pad = l.pad;
  const double range = colour_range > 0 ? colour_range : 1e-3;
  const float view_h = H - l.strip_h;

  auto project = [&](const Eigen::Vector3d& p) -> std::optional<Eigen::Vector2f> {
    const Eigen::Vector4f c =
        view_projection * Eigen::Vector4f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                          static_cast<float>(p.z()), 1.0f);
    if (c.w() <= 1e-6f) return std::nullopt;
    const float x = (c.x() / c.w() + 1) * 0.5f * W, y = (1 - c.y() / c.w()) * 0.5f * H;
    if (x < 0 || x > W || y < 0 || y > view_h) return std::nullopt;
    return Eigen::Vector2f(x, y);
  };

  // Probe: label beside the marker's head.
  if (frame.probe_xy && !frame.probe_name.empty()) {
    const Eigen::Vector3d head(frame.probe_xy->x(), frame.probe_xy->y(), probe_head_z);
    if (auto p = project(head)) {
      const float w = font->text_width(frame.probe_name);
      const float x = std::min(p->x() + 0.4f * line, W - margin - w - pad);
      const float y = p->y() - 0.3f * line;
      add_rectangle(out, x - pad, y - asc - 0.4f * pad, x + w + pad, y + 0.6f * pad + 0.25f * line,
                    kPanel);
      font->add_text(out, frame.probe_name, x, y, kProbe);
    }
  }
  // A chevron over a vehicle too small to find in a wide shot.
  for (const auto& v : frame.vehicles) {
    const double len = v.model ? vehicle_length(*v.model) : 10.0;
    const Eigen::Vector3d front = v.reference_position + Eigen::Vector3d(0, 0, 4.0);
    const Eigen::Vector3d back = front - Eigen::Vector3d(v.direction < 0 ? -len : len, 0, 0);
    auto a = project(front), b = project(back);
    if (!a || !b || (*a - *b).norm() > 3 * line) continue;
    const Eigen::Vector2f mid = 0.5f * (*a + *b) - Eigen::Vector2f(0, 0.3f * line);
    const float s = 0.45f * line;
    add_triangle(out, mid + Eigen::Vector2f(-s, -1.6f * s), mid + Eigen::Vector2f(s, -1.6f * s),
                 mid, kCursor);
  }

  // Title panel, top left (left of the inset and of a vertical colour bar).
  std::string factors = fmt::format("deformation \u00D7 {}", format_factor(amplification));
  if (std::abs(vehicle_amplification - amplification) > 1e-12 * amplification)
    factors += fmt::format(", vehicle motion \u00D7 {}", format_factor(vehicle_amplification));
  const bool side_bar = settings.colour_bar == "vertical" && l.strip_h == 0;
  float right_free = W - margin;
  if (l.inset_w > 0)
    right_free = l.inset_x - margin;
  else if (side_bar)
    right_free = W - margin - 5.5f * line;
  const float max_w = std::max(right_free - 2 * margin - 2 * pad, 6 * line);
  std::vector<std::string> lines = wrap_text(
      *font, frame.title.empty() ? std::string("vbi") : frame.title, max_w, settings.title_lines);
  const std::size_t title_count = lines.size();
  if (settings.details) {
    lines.push_back(fmt::format("t = {:.2f} s   v = {:.1f} m/s ({:.0f} km/h)", frame.time_s,
                                frame.speed_m_s, frame.speed_m_s * 3.6));
    lines.push_back(factors);
  }
  if (frame.traces && !frame.traces->empty()) {
    const auto& tr = frame.traces->front();
    lines.push_back(
        fmt::format("peak w = {} mm at t = {:.2f} s", format_mm(tr.peak_m), tr.peak_time_s));
  }
  if (!frame.note.empty()) lines.push_back(frame.note);
  for (std::size_t k = title_count; k < lines.size(); ++k)
    if (font->text_width(lines[k]) > max_w) lines[k] = wrap_text(*font, lines[k], max_w, 1)[0];
  float text_w = 0;
  for (const auto& s : lines) text_w = std::max(text_w, font->text_width(s));
  add_rectangle(out, margin, margin, margin + text_w + 2 * pad,
                margin + 2 * pad + line * static_cast<float>(lines.size()), kPanel);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const bool note = !frame.note.empty() && k + 1 == lines.size();
    font->add_text(out, lines[k], margin + pad, margin + pad + asc + line * static_cast<float>(k),
                   k < title_count ? kWhite : (note ? kCursor : kSoft));
  }

  // Inset frame and caption (the picture itself is composited after read-back).
  if (l.inset_w > 0) {
    const float border[4] = {0.95f, 0.95f, 0.95f, 1};
    add_rectangle(out, l.inset_x - 2, l.inset_y - 2, l.inset_x + l.inset_w + 2,
                  l.inset_y + l.inset_h + 2, border);
    const std::string cap =
        wrap_text(*font,
                  fmt::format("truck, motion \u00D7 {}", format_factor(vehicle_amplification)),
                  l.inset_w - 2 * pad, 1)
            .front();
    const float w = font->text_width(cap);
    const float y = l.inset_y + l.inset_h + 2;
    add_rectangle(out, l.inset_x + l.inset_w - w - 2 * pad, y, l.inset_x + l.inset_w + 2,
                  y + line + pad, kPanel);
    font->add_text(out, cap, l.inset_x + l.inset_w - w - pad, y + 0.5f * pad + asc, kSoft);
  }

  if (l.strip_h > 0) {
    if (settings.colour_bar != "none") {
      // Everything drawn so far lies above the strip (by a row); the strip's panel, axes
      // and curves are the same in every frame, only its cursor moves: the engine may keep
      // them with the background (DrawList::overlay_kept_begin).
      const float strip_top = H - l.strip_h;
      bool above = true;
      for (const auto& v : out) above = above && v.y <= strip_top - 1;
      const std::size_t begin = out.size();
      const std::size_t end = add_strip(out, frame, l);
      if (above) list.overlay_kept_begin = begin, list.overlay_kept_end = end;
    }
    return;
  }
  if (settings.colour_bar == "vertical") {
    // Panel at the right edge (under the inset): caption, then labels | gap | tick | bar.
    const float top = l.inset_w > 0 ? l.inset_y + l.inset_h + 2 * line : margin;
    const float bar_w = std::max(6.0f, std::round(0.018f * W));
    const float bar_top = top + pad + line * 1.3f;
    const float bar_h = std::max(3 * line, std::round(0.36f * H));
    const auto values = bar_values(range, bar_h >= 5.5f * line);
    float label_w = 0;
    for (double v : values) label_w = std::max(label_w, font->text_width(format_mm(v)));
    const float bar_x1 = W - margin - pad, bar_x0 = bar_x1 - bar_w;
    const float tick_x0 = bar_x0 - 0.3f * line, label_x1 = tick_x0 - 0.4f * line;
    const std::string caption = "deck w (mm)";
    const float left = std::min(label_x1 - label_w, bar_x1 - font->text_width(caption)) - pad;
    add_rectangle(out, left, top, W - margin, bar_top + bar_h + pad + 0.5f * line, kPanel);
    font->add_text(out, caption, bar_x1 - font->text_width(caption), top + pad + asc, kWhite);
    add_colour_bar(out, bar_x0, bar_top, bar_x1, bar_top + bar_h, true);
    for (std::size_t k = 0; k < values.size(); ++k) {
      const float y =
          bar_top + bar_h * static_cast<float>(k) / static_cast<float>(values.size() - 1);
      add_rectangle(out, tick_x0, y - 0.5f, bar_x0, y + 0.5f, kTick);
      const std::string s = format_mm(values[k]);
      font->add_text(out, s, label_x1 - font->text_width(s), y + 0.35f * asc, kSoft);
    }
  } else if (settings.colour_bar == "horizontal") {
    // Bottom right, labels under the bar: the layout for wide, short panels.
    const float bar_w = std::round(0.28f * W), bar_h = std::max(5.0f, std::round(0.35f * line));
    const float x1 = W - margin - pad, x0 = x1 - bar_w;
    const float y1 = H - margin - pad - line, y0 = y1 - bar_h;
    const std::string caption = "deck w (mm)";
    const float cw = font->text_width(caption);
    add_rectangle(out, x0 - cw - 2.5f * pad, y0 - pad, W - margin, H - margin, kPanel);
    font->add_text(out, caption, x0 - cw - 1.5f * pad, y1 + 0.35f * asc, kWhite);
    add_colour_bar(out, x0, y0, x1, y1, false);
    const auto values = bar_values(range, bar_w >= 14 * line);
    for (std::size_t k = 0; k < values.size(); ++k) {
      const float x = x1 - bar_w * static_cast<float>(k) / static_cast<float>(values.size() - 1);
      add_rectangle(out, x - 0.5f, y1, x + 0.5f, y1 + 0.25f * line, kTick);
      const std::string s = format_mm(values[k]);
      const float w = font->text_width(s);
      font->add_text(out, s, std::clamp(x - 0.5f * w, x0 - 0.5f * w, x1 - w + 0.5f * w),
                     y1 + 0.3f * line + asc, kSoft);
    }
  }
}

void Renderer::Impl::check(const FrameState& frame) const {
  const auto n = frame.bridge_displacement.size();
  if (n != 0 && n != model.dof_count())
    throw InputError(
        {}, "frame.bridge_displacement",
        fmt::format("expected {} DOFs (6 per node) or none, found {}", model.dof_count(), n));
  for (std::size_t k = 0; k < frame.vehicles.size(); ++k) {
    const auto& v = frame.vehicles[k];
    const auto key = fmt::format("frame.vehicles[{}]", k);
    if (v.model == nullptr) throw InputError({}, key, "no vehicle model given");
    if (v.dofs.size() > 0 && (v.assembled == nullptr || v.dofs.size() != v.assembled->size()))
      throw InputError({}, key + ".dofs",
                       fmt::format("expected {} vehicle DOFs, found {}",
                                   v.assembled ? v.assembled->size() : 0, v.dofs.size()));
  }
}

Camera Renderer::Impl::camera_for(const std::string& preset, const FrameState& frame,
                                  double aspect) const {
  std::optional<Eigen::Vector3d> focus;
  int direction = 1;
  if (!frame.vehicles.empty()) {
    focus = frame.vehicles.front().reference_position;
    direction = frame.vehicles.front().direction;
    // Ride with the amplified deck under the vehicle, so a close camera keeps the truck
    // in frame however far the deck is drawn to sag.
    focus->z() += amplification * deck_vertical(focus->x(), focus->y(), frame.bridge_displacement);
  }
  if (preset.empty() && !settings.camera_path.empty())
    return camera_on_path(settings.camera_path, frame.time_s, extent, aspect, focus, direction);
  return make_camera(preset.empty() ? settings.camera : preset, extent, aspect, focus, direction);
}

void Renderer::Impl::add_probe(Mesh& mesh, const FrameState& frame, const Camera& camera) {
  if (!frame.probe_xy) return;
  const double x = frame.probe_xy->x(), y = frame.probe_xy->y();
  const double z =
      surface_z0(x, y) + amplification * deck_vertical(x, y, frame.bridge_displacement);
  // A pin of constant size on screen: about 6 % of the view height tall.
  const double d = (camera.eye - Eigen::Vector3d(x, y, z)).norm();
  const double view = 2 * d * std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180);
  const double h = 0.06 * view, r = 0.006 * view;
  const std::vector<Eigen::Vector3d> ys(2, Eigen::Vector3d::UnitY()),
      zs(2, Eigen::Vector3d::UnitX());
  const Colour green = rgba(kProbe[0], kProbe[1], kProbe[2], 0.3);
  add_sweep(mesh, {Eigen::Vector3d(x, y, z), Eigen::Vector3d(x, y, z + h)}, ys, zs,
            circle_profile(r, 8), green, true);
  add_sweep(mesh, {Eigen::Vector3d(x, y, z + h), Eigen::Vector3d(x, y, z + h + 4 * r)}, ys, zs,
            circle_profile(2 * r, 12), green, true);
  probe_head_z = z + h + 4 * r;
}

namespace {

/// Drops the triangles wholly outside the view volume of `view_projection` (world ->
/// clip): those with all three corners beyond the same clip plane make no fragment, so
/// the picture is the same, and llvmpipe no longer transforms, clips and sets them up (a
/// close-up sees a few metres of a 400 m deck). Vertices stay; only indices go.
void cull_triangles(Mesh& mesh, const Eigen::Matrix4d& view_projection) {
  // Rows x, y, z and w of the matrix, in plain floats (a tight loop over every vertex).
  float r[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = static_cast<float>(view_projection(i, j));
  std::vector<std::uint8_t> outside(mesh.vertices.size());
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
    const float* p = mesh.vertices[k].position;
    float c[4];
    for (int i = 0; i < 4; ++i) c[i] = r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2] + r[i][3];
    // A margin of 0.1 % of w keeps triangles touching an edge despite float rounding.
    const float w = c[3] + 1e-3f * std::abs(c[3]);
    outside[k] = static_cast<std::uint8_t>((c[0] < -w) | (c[0] > w) << 1 | (c[1] < -w) << 2 |
                                           (c[1] > w) << 3 | (c[2] < -w) << 4 | (c[2] > w) << 5);
  }
  auto& idx = mesh.indices;
  const std::size_t n = idx.size();
  // The markers into the index list move with the triangles kept before them.
  std::size_t solid = std::min(mesh.solid_begin, n), background = std::min(mesh.background_end, n);
  std::size_t kept = 0, solid_kept = 0, background_kept = 0;
  for (std::size_t t = 0; t + 2 < n; t += 3) {
    if (t == solid) solid_kept = kept;
    if (t == background) background_kept = kept;
    if ((outside[idx[t]] & outside[idx[t + 1]] & outside[idx[t + 2]]) != 0) continue;
    idx[kept] = idx[t], idx[kept + 1] = idx[t + 1], idx[kept + 2] = idx[t + 2];
    kept += 3;
  }
  const std::size_t none = static_cast<std::size_t>(-1);  // Mesh's "no solids"
  mesh.solid_begin = mesh.solid_begin == none ? none : (solid < n ? solid_kept : kept);
  mesh.background_end = background < n ? background_kept : kept;
  idx.resize(kept);
}

}  // namespace

namespace {

/// An empty list keeping the storage of `list`'s vectors.
void recycle(DrawList& list) {
  DrawList fresh;
  fresh.mesh.vertices.swap(list.mesh.vertices);
  fresh.mesh.indices.swap(list.mesh.indices);
  fresh.overlay.swap(list.overlay);
  fresh.mesh.vertices.clear();
  fresh.mesh.indices.clear();
  fresh.overlay.clear();
  list = std::move(fresh);
}

}  // namespace

DrawList Renderer::build(const FrameState& frame) {
  DrawList list;
  build_into(frame, list);
  return list;
}

void Renderer::build_into(const FrameState& frame, DrawList& list) {
  auto& m = *impl_;
  m.check(frame);
  recycle(list);
  list.mesh.vertices.reserve(150000);
  list.mesh.indices.reserve(300000);
  const Impl::Layout layout = m.layout(frame);
  const double W = m.settings.width, H = m.settings.height;
  const double view_h = H - layout.strip_h;
  const double aspect = W / view_h;
  const Camera camera = m.camera_for("", frame, aspect);
  const Eigen::Matrix4d unsqueezed = camera.projection(aspect) * camera.view();
  auto view_scale = [](const Camera& c, double width_px, double height_px) {
    return Impl::ViewScale{
        c.eye, height_px / (2 * std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180)),
        c.projection(width_px / height_px) * c.view(), 0.5 * width_px, 0.5 * height_px};
  };

  // The deformed shape once; each view then takes the members it sees, at its own level
  // of detail (the wide shot does not draw the close-up's quarter-point rows).
  m.deform_deck(frame.bridge_displacement);
  m.deform_members(frame.bridge_displacement);
  // A camera that does not move (no path, a preset that frames the bridge, not the vehicle)
  // sees the same water and roads in every frame: the engine keeps their picture.
  const bool fixed_camera =
      m.settings.camera_path.empty() &&
      (m.settings.camera == "three-quarter" || m.settings.camera == "elevation");
  m.add_scene(list.mesh, frame, {view_scale(camera, W, view_h)}, unsqueezed, fixed_camera);
  m.has_inset = false;
  if (m.inset_engine && !frame.vehicles.empty()) {
    // The picture-in-picture: the same deformed geometry from the truck close-up, without
    // the probe marker and the overlays.
    const double ia = static_cast<double>(m.inset_engine->width()) / m.inset_engine->height();
    const Camera c = m.camera_for("truck-close-up", frame, ia);
    const Eigen::Matrix4d vp = c.projection(ia) * c.view();
    DrawList& in = m.inset_list;
    recycle(in);
    m.has_inset = true;
    m.add_scene(in.mesh, frame, {view_scale(c, m.inset_engine->width(), m.inset_engine->height())},
                vp, false);
    cull_triangles(in.mesh, vp);
    in.view = c.view().cast<float>();
    in.projection = c.projection(ia).cast<float>();
    in.camera_position = c.eye.cast<float>();
    in.lighting.sun_direction = Eigen::Vector3f(-0.35f, -0.55f, 0.76f).normalized();
    in.lighting.fog_start = static_cast<float>(4 * (c.eye - c.target).norm());
    in.lighting.fog_distance = static_cast<float>(1.2 * m.size);
  }
  m.add_probe(list.mesh, frame, camera);
  cull_triangles(list.mesh, unsqueezed);
  list.view = camera.view().cast<float>();
  // The 3D view fills the frame above the strip: the projection for a W x view_h
  // viewport, squeezed and shifted up in clip space (y' = a y + b w) so the sky shader,
  // which inverts the same matrix, stays consistent.
  Eigen::Matrix4d squeeze = Eigen::Matrix4d::Identity();
  squeeze(1, 1) = view_h / H;
  squeeze(1, 3) = layout.strip_h / H;
  const Eigen::Matrix4d projection = squeeze * camera.projection(aspect);
  list.projection = projection.cast<float>();
  list.camera_position = camera.eye.cast<float>();
  list.lighting.sun_direction = Eigen::Vector3f(-0.35f, -0.55f, 0.76f).normalized();
  // Haze only beyond the structure, thick enough that the water's far edge melts
  // into the horizon colour of the sky.
  const double to_centre = (camera.eye - 0.5 * (m.extent.min + m.extent.max)).norm();
  list.lighting.fog_start = static_cast<float>(to_centre + 0.5 * m.size);
  list.lighting.fog_distance = static_cast<float>(1.2 * m.size);
  m.add_overlay(list, frame, layout, list.projection * list.view);
  if (layout.strip_h > 0 && m.settings.colour_bar != "none")
    list.scene_rows = static_cast<int>(std::lround(H - layout.strip_h));
}

void Renderer::draw(const FrameState& frame) {
  auto& m = *impl_;
  build_into(frame, m.frame_list);
  m.engine->draw(m.frame_list);
  if (m.has_inset) m.inset_engine->draw(m.inset_list);
}
Image Renderer::read_back() { return impl_->engine->read_back(); }
Image Renderer::render(const FrameState& frame) {
  submit(frame);
  return collect();
}

void Renderer::submit(const FrameState& frame) {
  auto& m = *impl_;
  build_into(frame, m.frame_list);
  m.engine->submit(m.frame_list);
  if (m.has_inset) {
    // Queued behind the main view: its vertices are processed and binned here while the
    // rasteriser threads draw the main view.
    const auto layout = m.layout(frame);
    m.inset_x = static_cast<int>(layout.inset_x);
    m.inset_y = static_cast<int>(layout.inset_y);
    m.inset_engine->submit(m.inset_list);
  }
}

Image Renderer::collect() {
  auto& m = *impl_;
  Image image = m.engine->read_back();
  if (m.has_inset) {
    const Image inset = m.inset_engine->read_back();
    const int x0 = m.inset_x, y0 = m.inset_y;
    for (int y = 0; y < inset.height && y0 + y < image.height; ++y)
      std::copy_n(inset.pixel(0, y), 4 * std::min(inset.width, image.width - x0),
                  image.pixel(x0, y0 + y));
  }
  return image;
}

void Renderer::set_deck_colour_range(double range_m) {
  if (!std::isfinite(range_m) || range_m <= 0)
    throw InputError({}, "render.deck_colour_range",
                     fmt::format("expected > 0 m, found {}", range_m));
  impl_->colour_range = range_m;
}
double Renderer::largest_deck_deflection(const Eigen::VectorXd& u) const {
  const auto& m = *impl_;
  if (u.size() != m.model.dof_count())
    throw InputError(
        {}, "bridge_displacement",
        fmt::format("expected {} DOFs (6 per node), found {}", m.model.dof_count(), u.size()));
  double largest = 0;
  for (const auto& w : m.deck_weights)
    if (w.on_deck) largest = std::max(largest, std::abs(fem::apply(w.vertical, u)));
  return largest;
}

double Renderer::deck_colour_range() const { return impl_->colour_range; }
double Renderer::amplification() const { return impl_->amplification; }
const RenderSettings& Renderer::settings() const { return impl_->settings; }
const Engine& Renderer::engine() const { return *impl_->engine; }

}  // namespace vbi::render
