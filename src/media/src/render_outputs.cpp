// Frames, stills and animations of a finished study. One amplification and one
// colour range serve every case, so cases can be compared picture to picture.
//
// Frames are drawn at the animation's own rate (30 fps by default) on a time map that
// slows the video down while the truck is over the probe and speeds it up elsewhere;
// the states in between the solver's stored ones are interpolated linearly (bridge
// coordinates and vehicle DOFs alike, so the drawn displacement is the interpolated one).
// Frames are spread over the cores with oneTBB, one renderer (one OSMesa context) per
// worker thread, each frame written under its own index: the files do not depend on
// the thread count.
#include "vbi/media/render_outputs.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string_view>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/log.h"
#include "vbi/core/output_paths.h"
#include "vbi/core/progress.h"
#include "vbi/render/animation.h"
#include "vbi/render/image.h"
#include "vbi/render/layout.h"
#include "vbi/render/png.h"
#include "vbi/render/renderer.h"
#include "vbi/simulation/envelope.h"

namespace vbi::media {

using simulation::CaseOutcome;
using simulation::RenderSpec;
using simulation::StudySpec;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The deflection history at the case's first probe, with its peak.
std::optional<render::ProbeTrace> probe_trace(const CaseOutcome& c) {
  const auto& bridge = *c.spec->bridge;
  if (bridge.probes.empty() || c.realisations.empty()) return std::nullopt;
  const auto& h = c.realisations.front().history;
  const std::string column = bridge.probes.front().name + ".w_m";
  std::size_t tc = h.columns.size(), wc = h.columns.size();
  for (std::size_t k = 0; k < h.columns.size(); ++k) {
    if (h.columns[k] == "t_s") tc = k;
    if (h.columns[k] == column) wc = k;
  }
  if (tc == h.columns.size() || wc == h.columns.size() || h.rows.size() < 2) return std::nullopt;
  render::ProbeTrace t;
  t.label = c.spec->label.empty() ? c.spec->name : c.spec->label;
  for (const auto& row : h.rows) {
    t.time_s.push_back(row[tc]);
    t.deflection_m.push_back(row[wc]);
    if (std::abs(row[wc]) > std::abs(t.peak_m)) t.peak_m = row[wc], t.peak_time_s = row[tc];
  }
  return t;
}

/// m, the largest |vertical displacement| of a deck-line node over the stored states.
/// Only the deck nodes' vertical rows of the bridge map are formed (a few hundred rows
/// instead of every DOF), and all states go through them as one matrix product.
double largest_deck_displacement(const CaseOutcome& c) {
  const auto& bridge = *c.spec->bridge;
  const auto& frames = c.realisations.front().frames;
  std::vector<int> nodes;
  for (const auto& line : bridge.deck.lines)
    for (int b : line.beams)
      nodes.push_back(bridge.model.beams[b].node_i), nodes.push_back(bridge.model.beams[b].node_j);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  if (nodes.empty() || frames.empty()) return 0.0;
  const auto& rep = c.prepared->bridge();
  Eigen::MatrixXf rows(rep.size(), static_cast<Eigen::Index>(nodes.size()));
  for (std::size_t k = 0; k < nodes.size(); ++k)
    rows.col(static_cast<Eigen::Index>(k)) = rep.project({{6 * nodes[k] + 2, 1.0}}).cast<float>();
  Eigen::MatrixXf states(rep.size(), static_cast<Eigen::Index>(frames.size()));
  for (std::size_t f = 0; f < frames.size(); ++f)
    states.col(static_cast<Eigen::Index>(f)) = frames[f].bridge.cast<float>();
  // Only a nice round amplification is made of it, so single precision serves (as for the
  // envelopes), and the product of every deck node with every stored state takes a tenth
  // of the time (2 s of a default run before the frames, in double precision).
  return simulation::largest_abs_projection(rows, states);
}

/// The smallest 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^k at or above v (> 0): colour-bar ends
/// that read as round millimetres.
double nice_ceiling(double v) {
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * decade >= v * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

/// Everything one case needs to draw any instant.
struct CaseDraw {
  const CaseOutcome* c = nullptr;
  std::shared_ptr<std::vector<render::ProbeTrace>> traces;  // [0] this case, may be empty
  std::string probe;
  std::optional<Eigen::Vector2d> probe_xy;
  double t0 = 0, t1 = 0;  // s, stored states span
  double t_focus = 0;     // s, first vehicle's middle over the probe (or mid-deck)
  double peak_time = 0;   // s
};

CaseDraw case_draw(const CaseOutcome& c) {
  CaseDraw d;
  d.c = &c;
  const auto& frames = c.realisations.front().frames;
  d.t0 = frames.front().t;
  d.t1 = frames.back().t;
  d.traces = std::make_shared<std::vector<render::ProbeTrace>>();
  if (auto t = probe_trace(c)) d.traces->push_back(std::move(*t));
  const auto& bridge = *c.spec->bridge;
  double x = 0.5 * (bridge.deck.x_start + bridge.deck.x_end);
  if (!bridge.probes.empty()) {
    d.probe = bridge.probes.front().name;
    d.probe_xy = Eigen::Vector2d(bridge.probes.front().x, bridge.probes.front().y);
    x = bridge.probes.front().x;
  }
  d.t_focus = 0.5 * (d.t0 + d.t1);
  if (!c.prepared->vehicles().empty()) {
    const auto& v = c.prepared->vehicles().front();
    // The truck's middle over the point: its reference (front axle) a few metres past it.
    // Follows the motion law (docs/vehicle-motion.md); a vehicle stopping short keeps the middle.
    const double s_focus = (x + 3.0 * v.direction - v.start_x) * v.direction;
    const double t_focus = s_focus > 0 ? v.time_to_travel(s_focus) : 0.0;
    if (v.speed > 0 && std::isfinite(t_focus)) d.t_focus = t_focus;
  }
  d.t_focus = std::clamp(d.t_focus, d.t0, d.t1);
  d.peak_time = d.traces->empty() ? d.t_focus : d.traces->front().peak_time_s;
  return d;
}

/// The stored states around simulated time t and the weight of the later one.
struct Bracket {
  std::size_t i = 0, j = 0;
  double w = 0;
};
Bracket bracket(const CaseDraw& d, double t) {
  const auto& frames = d.c->realisations.front().frames;
  Bracket b;
  auto it = std::upper_bound(frames.begin(), frames.end(), t,
                             [](double v, const auto& f) { return v < f.t; });
  b.i = it == frames.begin() ? 0 : static_cast<std::size_t>(it - frames.begin()) - 1;
  b.j = std::min(b.i + 1, frames.size() - 1);
  const double span = frames[b.j].t - frames[b.i].t;
  b.w = span > 0 ? std::clamp((t - frames[b.i].t) / span, 0.0, 1.0) : 0.0;
  return b;
}

/// The bridge coordinates at t, interpolated linearly between the stored ones.
Eigen::VectorXd coordinates_at(const CaseDraw& d, double t) {
  const auto& frames = d.c->realisations.front().frames;
  const Bracket b = bracket(d, t);
  return (1 - b.w) * frames[b.i].bridge + b.w * frames[b.j].bridge;
}

/// Full bridge displacements at `times`, one column each. Mapping coordinates to every
/// DOF reads all the mode shapes (1,400 modes x 20,292 DOFs, 0.2 GB on the arch study):
/// about 19 ms of CPU per frame as a matrix-vector product, 5 ms per column as a product
/// with a block of 32 (measured, -O3, this machine). Batches of a fixed width, spread
/// over the cores: the bytes do not depend on the thread count.
Eigen::MatrixXd displacements_at(const CaseDraw& d, const std::vector<double>& times) {
  constexpr std::size_t kBatch = 32;
  const auto& rep = d.c->prepared->bridge();
  const std::size_t n = times.size();
  Eigen::MatrixXd out;
  if (n == 0) return out;
  const std::size_t batches = (n + kBatch - 1) / kBatch;
  std::vector<Eigen::MatrixXd> parts(batches);
  tbb::parallel_for(std::size_t{0}, batches, [&](std::size_t b) {
    const std::size_t first = b * kBatch, count = std::min(kBatch, n - first);
    Eigen::MatrixXd q(rep.size(), static_cast<Eigen::Index>(count));
    for (std::size_t k = 0; k < count; ++k)
      q.col(static_cast<Eigen::Index>(k)) = coordinates_at(d, times[first + k]);
    parts[b] = rep.full_displacements(q);
  });
  out.resize(parts.front().rows(), static_cast<Eigen::Index>(n));
  for (std::size_t b = 0; b < batches; ++b)
    out.middleCols(static_cast<Eigen::Index>(b * kBatch), parts[b].cols()) = parts[b];
  return out;
}

/// The state at simulated time t, interpolated linearly between the stored ones; the
/// bridge's displacement is `u` when given (a column of displacements_at()).
render::FrameState state_at(const CaseDraw& d, double t, const Eigen::VectorXd* u = nullptr) {
  const auto& c = *d.c;
  const auto& frames = c.realisations.front().frames;
  const Bracket b = bracket(d, t);
  const std::size_t i = b.i, j = b.j;
  const double w = b.w;
  render::FrameState s;
  s.time_s = t;
  s.title = c.spec->label.empty() ? c.spec->name : c.spec->label;
  s.speed_m_s = c.prepared->vehicles().empty() ? 0.0 : c.prepared->vehicles().front().speed_at(t);
  s.bridge_displacement = u ? *u : c.prepared->bridge().full_displacement(coordinates_at(d, t));
  const auto& vehicles = c.prepared->vehicles();
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const auto& v = vehicles[k];
    render::VehicleFrame vf;
    vf.model = &v.model;
    vf.assembled = &v.assembled;
    vf.direction = v.direction;
    vf.reference_position =
        Eigen::Vector3d(v.reference_x(t), v.lane_y, c.spec->bridge->deck.surface_z_offset);
    vf.dofs = (1 - w) * frames[i].vehicles[k] + w * frames[j].vehicles[k];
    s.vehicles.push_back(std::move(vf));
  }
  s.probe_name = d.probe;
  s.probe_xy = d.probe_xy;
  s.traces = d.traces;
  return s;
}

/// Simulated time of every video frame: the scene's time map, or slow motion over a
/// window centred on t_focus and fast forward elsewhere. Piecewise linear in both.
std::vector<double> frame_times(const RenderSpec& r, const CaseDraw& d) {
  double t0 = d.t0, t1 = d.t1;
  if (r.duration_s > 0) t1 = std::min(t1, t0 + r.duration_s);
  std::vector<std::pair<double, double>> knots = r.time_map;  // (sim, video)
  if (knots.empty()) {
    const double a = std::clamp(d.t_focus - 0.5 * r.slow_window_s, t0, t1);
    const double b = std::clamp(d.t_focus + 0.5 * r.slow_window_s, t0, t1);
    knots.emplace_back(t0, 0.0);
    if (a > t0) knots.emplace_back(a, knots.back().second + (a - t0) / r.fast_forward);
    if (b > a) knots.emplace_back(b, knots.back().second + (b - a) / r.slow_motion);
    if (t1 > b) knots.emplace_back(t1, knots.back().second + (t1 - b) / r.fast_forward);
  }
  std::vector<double> times;
  if (knots.size() < 2) return {t0};
  const double video_end = knots.back().second;
  std::size_t k = 0;
  for (long n = 0;; ++n) {
    const double v = knots.front().second + static_cast<double>(n) / r.fps;
    if (v > video_end + 1e-9) break;
    while (k + 2 < knots.size() && knots[k + 1].second < v) ++k;
    const auto& [sa, va] = knots[k];
    const auto& [sb, vb] = knots[k + 1];
    const double t = sa + (sb - sa) * std::clamp((v - va) / (vb - va), 0.0, 1.0);
    if (t >= d.t0 - 1e-9 && t <= d.t1 + 1e-9) times.push_back(std::clamp(t, d.t0, d.t1));
  }
  return times;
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
  s.inset = r.inset;
  s.strip = r.strip;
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

std::vector<render::CameraKey> camera_keys(const RenderSpec& r) {
  std::vector<render::CameraKey> keys;
  for (const auto& k : r.camera_path) {
    render::CameraKey c;
    c.time_s = k.time_s;
    c.preset = k.preset;
    c.eye = k.eye;
    c.target = k.target;
    c.fov_y_deg = k.fov_deg;
    keys.push_back(std::move(c));
  }
  return keys;
}

std::string peak_note(const CaseDraw& d) {
  if (d.traces->empty()) return "still at the first vehicle over mid-deck";
  const double mm = 1e3 * d.traces->front().peak_m;
  return fmt::format("still at the peak deflection: w = {}{:.2f} mm at t = {:.2f} s",
                     mm < 0 ? "\u2212" : "", std::abs(mm), d.peak_time);
}

/// Draws frames 0..n-1 into DIR/frame_NNNNN.png over the TBB workers and, with an
/// `encoder`, hands them to it in order as they are done. `make` builds one painter per
/// worker thread (its renderers own OSMesa contexts, current on that thread only);
/// painter(i) returns frame i. Each free worker takes the next frame number, so frames
/// finish nearly in order and only a few wait for their turn in the video.
template <class Make>
void draw_frames(std::size_t n, const fs::path& dir, Make make, Progress& progress,
                 std::atomic<std::size_t>& done, render::AnimationEncoder* encoder) {
  using Painter = decltype(make());
  tbb::enumerable_thread_specific<std::optional<Painter>> painters;
  std::mutex mutex;  // the progress line, and the frames waiting for the encoder
  std::map<std::size_t, render::Image> waiting;
  std::size_t next_to_encode = 0;
  std::atomic<std::size_t> next{0};
  const int workers = std::max(1, tbb::this_task_arena::max_concurrency());
  tbb::parallel_for(0, workers, [&](int) {
    auto& p = painters.local();
    if (!p) p.emplace(make());
    for (std::size_t i = next++; i < n; i = next++) {
      render::Image image = (*p)(i);
      render::write_png(dir / fmt::format("frame_{:05d}.png", i), image);
      std::lock_guard lock(mutex);
      progress.update(static_cast<double>(++done));
      if (encoder == nullptr) continue;
      waiting.emplace(i, std::move(image));
      for (auto it = waiting.begin(); it != waiting.end() && it->first == next_to_encode;
           it = waiting.erase(it), ++next_to_encode)
        encoder->add(it->second);
    }
  });
}

/// The renderers of one case's animation, and how they draw frame i.
struct CasePainter {
  std::unique_ptr<render::Renderer> r;
  const CaseDraw* d;
  const std::vector<double>* times;
  const Eigen::MatrixXd* u;  // displacements_at(*d, *times)
  render::Image operator()(std::size_t i) {
    const Eigen::VectorXd ui = u->col(static_cast<Eigen::Index>(i));
    return r->render(state_at(*d, (*times)[i], &ui));
  }
};

struct SidePainter {
  std::unique_ptr<render::Renderer> top, bottom;
  const CaseDraw *a, *b;
  const std::vector<double>* times;
  std::shared_ptr<std::vector<render::ProbeTrace>> both;  // partner first, then baseline
  const Eigen::MatrixXd *ua = nullptr, *ub = nullptr;     // displacements_at(a or b, *times)
  render::Image operator()(std::size_t i) const {
    const double t = (*times)[i];
    std::optional<Eigen::VectorXd> ca, cb;
    if (ua) ca = ua->col(static_cast<Eigen::Index>(i));
    if (ub) cb = ub->col(static_cast<Eigen::Index>(i));
    auto sa = state_at(*a, t, ca ? &*ca : nullptr);
    auto sb = state_at(*b, t, cb ? &*cb : nullptr);
    sb.traces = both;
    // Both panels queued before either is read back: the lower one's geometry is built
    // while llvmpipe's rasteriser threads draw the upper one.
    top->submit(sa);
    bottom->submit(sb);
    const render::Image upper = top->collect();
    return render::stack_vertically(upper, bottom->collect());
  }
};

}  // namespace

void render_outputs(const fs::path& out, const StudySpec& study,
                    const std::vector<CaseOutcome>& outcomes) {
  // Wall and CPU time of each stage (vbi's threads, llvmpipe's among them, and the ffmpeg
  // processes it waited for), printed with --verbose: where the render phase goes.
  auto cpu_now = [] {
    double s = 0;
    for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
      rusage u{};
      getrusage(who, &u);
      for (const auto& t : {u.ru_utime, u.ru_stime})
        s += static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    }
    return s;
  };
  auto clock = std::chrono::steady_clock::now();
  double cpu = cpu_now();
  auto stage = [&](std::string_view what) {
    const auto now = std::chrono::steady_clock::now();
    const double c = cpu_now();
    log::verbose("render: {} {:.2f} s wall, {:.2f} s CPU", what,
                 std::chrono::duration<double>(now - clock).count(), c - cpu);
    clock = now;
    cpu = c;
  };
  json summary;
  {
    std::ifstream in(out / "summary.json");
    if (!in) throw Error(fmt::format("{}: cannot read", (out / "summary.json").string()));
    summary = json::parse(in);
  }
  std::vector<CaseDraw> cases;
  for (const auto& c : outcomes)
    if (c.spec->render.enabled && !c.realisations.empty() && !c.realisations.front().frames.empty())
      cases.push_back(case_draw(c));
  if (cases.empty()) return;
  double largest_peak = 0;
  for (const auto& d : cases)
    if (!d.traces->empty())
      largest_peak = std::max(largest_peak, std::abs(d.traces->front().peak_m));
  const auto& first = *cases.front().c;
  // The whole deck's largest motion sets an automatic amplification, and the colour range
  // when no probe has a history; otherwise it is not needed.
  double largest = 0;
  if (first.spec->render.amplification <= 0 || largest_peak <= 0) {
    // Case by case over the cores (each is a product of all its stored states); the
    // largest of the cases' maxima is the same in any order.
    std::vector<double> each(cases.size(), 0.0);
    tbb::parallel_for(std::size_t{0}, cases.size(),
                      [&](std::size_t k) { each[k] = largest_deck_displacement(*cases[k].c); });
    for (double v : each) largest = std::max(largest, v);
  }
  double amplification = first.spec->render.amplification > 0
                             ? first.spec->render.amplification
                             : render::automatic_amplification(first.spec->bridge->model, largest);
  // The colour range is symmetric about zero and ends at the study's largest probe peak
  // (rounded up): the deck elsewhere may move more, and saturates, but the point the
  // study compares uses the whole scale.
  const double reference = largest_peak > 0 ? largest_peak : largest;
  const double colour_range = reference > 0 ? nice_ceiling(reference) : 1e-3;
  log::info("rendering {} case{} (amplification x{:g}, colour range +-{:g} mm)", cases.size(),
            cases.size() == 1 ? "" : "s", amplification, 1e3 * colour_range);
  stage("amplification and colour range");

  const CaseDraw* baseline = nullptr;
  const CaseDraw* partner = nullptr;
  for (const auto& d : cases) {
    if (d.c->spec->name == study.baseline) baseline = &d;
    if (d.c->spec->name == study.side_by_side) partner = &d;
  }
  const bool side = baseline != nullptr && partner != nullptr && baseline != partner;
  // In a study every case gets stills; the baseline is animated, and the side-by-side
  // animation shows the partner (CPU rendering makes seven animations a long wait).
  auto animated = [&](const CaseDraw* d) {
    return !study.is_study || d == baseline || (d == partner && !side);
  };
  std::vector<std::vector<double>> times(cases.size());
  std::size_t total = 0;
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (animated(&cases[k])) {
      times[k] = frame_times(cases[k].c->spec->render, cases[k]);
      total += times[k].size();
    }
  std::vector<double> side_times;
  if (side) {
    side_times = frame_times(baseline->c->spec->render, *baseline);
    total += side_times.size();
  }
  // Every renderer below takes its OSMesa engines from here and gives them back: a new
  // context costs more than a frame (see render::EnginePool), and there are dozens of
  // renderers (a still each, a poster each, a set per worker and animation).
  render::EnginePool pool;
  Progress progress("rendering", static_cast<double>(std::max<std::size_t>(total, 1)));
  std::atomic<std::size_t> done{0};
  bool notice_shown = false;
  auto show_notice = [&](const render::AnimationResult& anim) {
    if (anim.made || notice_shown) return;
    progress.finish();
    log::info("{}", anim.notice);
    notice_shown = true;
  };

  Eigen::MatrixXd baseline_u;  // the baseline's displacements at side_times, if made
  auto& cases_json = summary["cases"];
  // Stills for the report, at the moment of each case's peak: every case and camera is
  // its own task (a renderer each), so the two cores share them.
  {
    std::vector<std::pair<std::size_t, std::string>> jobs;
    for (std::size_t k = 0; k < cases.size(); ++k)
      for (const auto& camera : cases[k].c->spec->render.stills_cameras)
        jobs.emplace_back(k, camera);
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
      const CaseDraw& d = cases[jobs[j].first];
      const auto& spec = *d.c->spec;
      auto settings = settings_for(spec.render, jobs[j].second, colour_range);
      render::Renderer r(spec.bridge->model, spec.bridge->deck, settings, amplification, &pool);
      auto s = state_at(d, d.peak_time);
      s.note = peak_note(d);
      render::write_png(path_inside(out, fs::path("stills") /
                                             fmt::format("{}-{}.png", spec.name, jobs[j].second)),
                        r.render(s));
    });
  }
  stage("stills");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseDraw& d = cases[k];
    const auto& spec = *d.c->spec;
    json* cj = nullptr;
    for (auto& j : cases_json)
      if (j["name"] == spec.name) cj = &j;
    auto peak_state = [&] {
      auto s = state_at(d, d.peak_time);
      s.note = peak_note(d);
      return s;
    };
    json stills = json::array();
    for (const auto& camera : spec.render.stills_cameras)
      stills.push_back((fs::path("stills") / fmt::format("{}-{}.png", spec.name, camera)).string());
    if (cj) (*cj)["stills"] = stills;
    if (!animated(&d)) continue;
    // The frame sequence, its poster (the peak in the animation's own camera) and video.
    auto settings = settings_for(spec.render, spec.render.camera, colour_range);
    settings.camera_path = camera_keys(spec.render);
    const fs::path dir = path_inside(out, fs::path("frames") / spec.name);
    // A shorter rerun must not leave stale frames behind; only vbi's own files go.
    remove_outputs_in(out, fs::path("frames") / spec.name, is_frame_file);
    fs::create_directories(dir);
    const auto& t = times[k];
    Eigen::MatrixXd u = displacements_at(d, t);
    stage(spec.name + " states");
    const bool want_preview = &d == baseline || cases.size() == 1;
    fs::path mp4 = fs::path("animation") / (spec.name + ".mp4");
    fs::path preview = want_preview ? fs::path("animation") / (spec.name + ".webp") : fs::path();
    fs::create_directories(out / "animation");
    render::AnimationEncoder encoder(spec.render.fps, settings.width, settings.height,
                                     path_inside(out, mp4),
                                     preview.empty() ? fs::path() : path_inside(out, preview));
    draw_frames(
        t.size(), dir,
        [&] {
          return CasePainter{
              std::make_unique<render::Renderer>(spec.bridge->model, spec.bridge->deck, settings,
                                                 amplification, &pool),
              &d, &t, &u};
        },
        progress, done, encoder.active() ? &encoder : nullptr);
    stage(spec.name + " frames");
    // The side-by-side animation's upper panel is the baseline at the same instants.
    if (&d == baseline && side && t == side_times) baseline_u = std::move(u);
    fs::path poster = fs::path("animation") / (spec.name + "-poster.png");
    {
      render::Renderer r(spec.bridge->model, spec.bridge->deck, settings, amplification, &pool);
      render::write_png(path_inside(out, poster), r.render(peak_state()));
    }
    auto anim = encoder.finish();
    stage(spec.name + " poster and video");
    if (cj) {
      (*cj)["frames"] = {{"folder", (fs::path("frames") / spec.name).string()},
                         {"count", t.size()},
                         {"fps", spec.render.fps},
                         {"amplification", amplification}};
      (*cj)["poster"] = poster.string();
      if (anim.made) {
        (*cj)["animation"] = mp4.string();
        if (!preview.empty()) (*cj)["preview"] = preview.string();
      }
    }
    show_notice(anim);
  }

  if (side) {
    // The baseline above the chosen reinforced case, in step and at the same scale, each
    // at full width; the lower panel carries the one colour bar, as the axis of a strip
    // with both deflection histories.
    const auto& rs = baseline->c->spec->render;
    auto base = settings_for(rs, rs.camera, colour_range);
    base.camera_path = camera_keys(rs);
    // Named members, not a structured binding: clang 14 cannot capture one in `make`.
    const auto panels = render::stacked_panel_settings(base);
    const render::RenderSettings& top_settings = panels.first;
    const render::RenderSettings& bottom_settings = panels.second;
    auto both = std::make_shared<std::vector<render::ProbeTrace>>();
    if (!partner->traces->empty()) both->push_back(partner->traces->front());
    if (!baseline->traces->empty()) both->push_back(baseline->traces->front());
    auto make = [&] {
      return SidePainter{std::make_unique<render::Renderer>(baseline->c->spec->bridge->model,
                                                            baseline->c->spec->bridge->deck,
                                                            top_settings, amplification, &pool),
                         std::make_unique<render::Renderer>(partner->c->spec->bridge->model,
                                                            partner->c->spec->bridge->deck,
                                                            bottom_settings, amplification, &pool),
                         baseline,
                         partner,
                         &side_times,
                         both};
    };
    const fs::path dir = path_inside(out, fs::path("frames") / "side-by-side");
    remove_outputs_in(out, fs::path("frames") / "side-by-side", is_frame_file);
    fs::create_directories(dir);
    if (baseline_u.cols() != static_cast<Eigen::Index>(side_times.size()))
      baseline_u = displacements_at(*baseline, side_times);
    const Eigen::MatrixXd partner_u = displacements_at(*partner, side_times);
    stage("side-by-side states");
    auto make_frame_painter = [&] {
      auto p = make();
      p.ua = &baseline_u;
      p.ub = &partner_u;
      return p;
    };
    const fs::path mp4 = fs::path("animation") / "side-by-side.mp4";
    fs::create_directories(out / "animation");
    render::AnimationEncoder encoder(rs.fps, base.width, base.height, path_inside(out, mp4), {});
    draw_frames(side_times.size(), dir, make_frame_painter, progress, done,
                encoder.active() ? &encoder : nullptr);
    stage("side-by-side frames");
    {
      std::vector<double> at_peak{baseline->peak_time};
      auto painter = make();
      painter.times = &at_peak;
      render::write_png(path_inside(out, fs::path("animation") / "side-by-side-poster.png"),
                        painter(0));
      summary["side_by_side_poster"] = "animation/side-by-side-poster.png";
    }
    auto anim = encoder.finish();
    stage("side-by-side poster and video");
    if (anim.made) summary["side_by_side"] = mp4.string();
    summary["side_by_side_cases"] = {baseline->c->spec->name, partner->c->spec->name};
    show_notice(anim);
  }
  progress.finish();
  summary["render"] = {{"amplification", amplification}, {"deck_colour_range_m", colour_range}};
  write_file_atomic(out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace vbi::media
