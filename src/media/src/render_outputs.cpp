// Frames, stills and animations of a finished study. One amplification and one
// colour range serve every case, so cases can be compared picture to picture.
#include "vbi/media/render_outputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_paths.h"
#include "vbi/core/progress.h"
#include "vbi/render/animation.h"
#include "vbi/render/image.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"

namespace vbi::media {

using simulation::CaseOutcome;
using simulation::FrameRecord;
using simulation::RenderSpec;
using simulation::StudySpec;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

render::FrameState frame_state(const CaseOutcome& c, const FrameRecord& f) {
  render::FrameState s;
  s.time_s = f.t;
  s.title = c.spec->label;
  s.speed_m_s = c.prepared->vehicles().empty() ? 0.0 : c.prepared->vehicles().front().speed_at(f.t);
  s.bridge_displacement = c.prepared->bridge().full_displacement(f.bridge);
  const auto& vehicles = c.prepared->vehicles();
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const auto& v = vehicles[k];
    render::VehicleFrame vf;
    vf.model = &v.model;
    vf.assembled = &v.assembled;
    vf.direction = v.direction;
    vf.reference_position =
        Eigen::Vector3d(v.reference_x(f.t), v.lane_y, c.spec->bridge->deck.surface_z_offset);
    vf.dofs = f.vehicles[k];
    s.vehicles.push_back(std::move(vf));
  }
  return s;
}

double largest_deck_displacement(const CaseOutcome& c) {
  const auto& bridge = *c.spec->bridge;
  std::vector<int> nodes;
  for (const auto& line : bridge.deck.lines)
    for (int b : line.beams)
      nodes.push_back(bridge.model.beams[b].node_i), nodes.push_back(bridge.model.beams[b].node_j);
  double m = 0;
  for (const auto& f : c.realisations.front().frames) {
    Eigen::VectorXd u = c.prepared->bridge().full_displacement(f.bridge);
    for (int n : nodes) m = std::max(m, std::abs(u[6 * n + 2]));
  }
  return m;
}

// The frame nearest to the instant the first vehicle's reference is at the probe (or mid-deck).
std::size_t still_frame(const CaseOutcome& c) {
  const auto& frames = c.realisations.front().frames;
  if (frames.empty() || c.prepared->vehicles().empty()) return 0;
  const auto& bridge = *c.spec->bridge;
  double x = bridge.probes.empty() ? 0.5 * (bridge.deck.x_start + bridge.deck.x_end)
                                   : bridge.probes.front().x;
  const auto& v = c.prepared->vehicles().front();
  std::size_t best = 0;
  double best_d = 1e300;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    // The truck's middle over the point: its reference (front axle) a few metres past it.
    double d = std::abs(v.reference_x(frames[i].t) - x - 3.0 * v.direction);
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

render::RenderSettings settings_for(const RenderSpec& r, const std::string& camera,
                                    double colour_range) {
  render::RenderSettings s;
  s.width = r.width;
  s.height = r.height;
  s.msaa = r.msaa;
  s.fps = r.fps;
  s.camera = camera;
  s.vehicle_amplification = r.vehicle_amplification;
  s.deck_colour_range_m = colour_range;
  return s;
}

// What vbi itself puts in a frames folder: frame_NNNNN.png and, from a killed run, the
// hidden temporaries of those (see temp_name_for). Nothing else there is ever deleted.
bool is_frame_file(const std::string& name) {
  auto frame = [](std::string_view s) {
    if (s.size() != 15 || s.substr(0, 6) != "frame_" || s.substr(11) != ".png") return false;
    return std::all_of(s.begin() + 6, s.begin() + 11, [](char c) { return c >= '0' && c <= '9'; });
  };
  if (frame(name)) return true;
  // ".frame_NNNNN.tmpPID-K.png"
  return name.size() > 16 && name.rfind(".frame_", 0) == 0 && name.find(".tmp", 12) == 12 &&
         name.size() >= 4 && name.substr(name.size() - 4) == ".png";
}

std::size_t frame_count(const CaseOutcome& c) {
  const auto& frames = c.realisations.front().frames;
  const auto& r = c.spec->render;
  if (r.duration_s <= 0) return frames.size();
  return std::min(frames.size(), static_cast<std::size_t>(std::floor(r.duration_s * r.fps)) + 1);
}

}  // namespace

void render_outputs(const fs::path& out, const StudySpec& study,
                    const std::vector<CaseOutcome>& outcomes) {
  json summary;
  {
    std::ifstream in(out / "summary.json");
    if (!in) throw Error(fmt::format("{}: cannot read", (out / "summary.json").string()));
    summary = json::parse(in);
  }
  std::vector<const CaseOutcome*> cases;
  for (const auto& c : outcomes)
    if (c.spec->render.enabled && !c.realisations.empty() && !c.realisations.front().frames.empty())
      cases.push_back(&c);
  if (cases.empty()) return;
  double largest = 0;
  for (const auto* c : cases) largest = std::max(largest, largest_deck_displacement(*c));
  const auto& first = *cases.front();
  double amplification = first.spec->render.amplification > 0
                             ? first.spec->render.amplification
                             : render::automatic_amplification(first.spec->bridge->model, largest);
  const double colour_range = largest > 0 ? largest : 1e-3;
  log::info("rendering {} case{} (amplification x{:g})", cases.size(), cases.size() == 1 ? "" : "s",
            amplification);

  const CaseOutcome* baseline = nullptr;
  const CaseOutcome* partner = nullptr;
  for (const auto* c : cases) {
    if (c->spec->name == study.baseline) baseline = c;
    if (c->spec->name == study.side_by_side) partner = c;
  }
  // In a study every case gets stills; the baseline and the side-by-side partner are
  // animated (CPU rendering makes seven full animations a long wait for little gain).
  auto animated = [&](const CaseOutcome* c) {
    return !study.is_study || c == baseline || c == partner;
  };
  std::size_t total = 0;
  for (const auto* c : cases)
    if (animated(c)) total += frame_count(*c);
  const bool side = baseline != nullptr && partner != nullptr && baseline != partner;
  if (side) total += std::min(frame_count(*baseline), frame_count(*partner));
  Progress progress("rendering", static_cast<double>(total));
  std::size_t done = 0;
  bool notice_shown = false;

  auto& cases_json = summary["cases"];
  for (const auto* c : cases) {
    const auto& spec = *c->spec;
    const auto& frames = c->realisations.front().frames;
    json* cj = nullptr;
    for (auto& j : cases_json)
      if (j["name"] == spec.name) cj = &j;
    // Stills for the report.
    json stills = json::array();
    std::size_t si = still_frame(*c);
    for (const auto& camera : spec.render.stills_cameras) {
      render::Renderer r(spec.bridge->model, spec.bridge->deck,
                         settings_for(spec.render, camera, colour_range), amplification);
      fs::path rel = fs::path("stills") / fmt::format("{}-{}.png", spec.name, camera);
      render::write_png(path_inside(out, rel), r.render(frame_state(*c, frames[si])));
      stills.push_back(rel.string());
    }
    if (cj) (*cj)["stills"] = stills;
    if (!animated(c)) continue;
    // The frame sequence and its animation.
    render::Renderer r(spec.bridge->model, spec.bridge->deck,
                       settings_for(spec.render, spec.render.camera, colour_range), amplification);
    const std::size_t n = frame_count(*c);
    // A shorter rerun must not leave stale frames behind; only vbi's own files go.
    remove_outputs_in(out, fs::path("frames") / spec.name, is_frame_file);
    for (std::size_t i = 0; i < n; ++i) {
      render::write_png(render::frame_path(out, spec.name, static_cast<int>(i)),
                        r.render(frame_state(*c, frames[i])));
      progress.update(static_cast<double>(++done));
    }
    const bool want_preview = c == baseline || cases.size() == 1;
    fs::path mp4 = fs::path("animation") / (spec.name + ".mp4");
    fs::path preview = want_preview ? fs::path("animation") / (spec.name + ".webp") : fs::path();
    fs::create_directories(out / "animation");
    auto anim = render::assemble_animation(
        path_inside(out, fs::path("frames") / spec.name), spec.render.fps, path_inside(out, mp4),
        preview.empty() ? fs::path() : path_inside(out, preview));
    if (cj) {
      (*cj)["frames"] = {{"folder", (fs::path("frames") / spec.name).string()},
                         {"count", n},
                         {"fps", spec.render.fps},
                         {"amplification", amplification}};
      if (anim.made) {
        (*cj)["animation"] = mp4.string();
        if (!preview.empty()) (*cj)["preview"] = preview.string();
      }
    }
    if (!anim.made && !notice_shown) {
      progress.finish();
      log::info("{}", anim.notice);
      notice_shown = true;
    }
  }

  if (side) {
    // The baseline and the chosen reinforced case in step, at the same scale.
    const auto& rs = baseline->spec->render;
    RenderSpec half = rs;
    half.width = std::max(16, rs.width / 2 / 2 * 2);
    render::Renderer left(baseline->spec->bridge->model, baseline->spec->bridge->deck,
                          settings_for(half, rs.camera, colour_range), amplification);
    render::Renderer right(partner->spec->bridge->model, partner->spec->bridge->deck,
                           settings_for(half, rs.camera, colour_range), amplification);
    const std::size_t n = std::min(frame_count(*baseline), frame_count(*partner));
    remove_outputs_in(out, fs::path("frames") / "side-by-side", is_frame_file);
    const auto& fa = baseline->realisations.front().frames;
    const auto& fb = partner->realisations.front().frames;
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // The cases may step differently: pair each frame with the partner's nearest in time.
      while (j + 1 < fb.size() && std::abs(fb[j + 1].t - fa[i].t) <= std::abs(fb[j].t - fa[i].t))
        ++j;
      auto a = left.render(frame_state(*baseline, fa[i]));
      auto b = right.render(frame_state(*partner, fb[j]));
      render::write_png(render::frame_path(out, "side-by-side", static_cast<int>(i)),
                        render::side_by_side(a, b));
      progress.update(static_cast<double>(++done));
    }
    fs::path mp4 = fs::path("animation") / "side-by-side.mp4";
    auto anim = render::assemble_animation(out / "frames" / "side-by-side", rs.fps, out / mp4, {});
    if (anim.made) summary["side_by_side"] = mp4.string();
    summary["side_by_side_cases"] = {baseline->spec->name, partner->spec->name};
  }
  progress.finish();
  summary["render"] = {{"amplification", amplification}, {"deck_colour_range_m", colour_range}};
  write_file_atomic(out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace vbi::media
