#include "synthetic_results.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace vbi::report::testing {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

/// The folders this process made, removed when it exits unless a test failed (then they
/// are kept for a look). Without this every ctest run left ~50 folders of stills behind.
class FixtureFolders {
 public:
  ~FixtureFolders() {
    if (::testing::UnitTest::GetInstance()->Failed()) return;
    std::error_code ec;
    for (const auto& d : dirs_) fs::remove_all(d, ec);
  }
  void add(const fs::path& d) { dirs_.push_back(d); }

 private:
  std::vector<fs::path> dirs_;
};

}  // namespace

fs::path fixture_dir(const std::string& name) {
  // ctest runs each test in its own process, several at once: one folder per process,
  // or two tests rebuilding the same fixture race each other.
  static FixtureFolders made;
  fs::path dir =
      fs::path(VBI_TEST_BINARY_DIR) / "report-fixtures" / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  made.add(dir);
  return dir;
}

void write_test_png(const fs::path& path, int width, int height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width * height * 3));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      auto* px = &pixels[static_cast<std::size_t>((y * width + x) * 3)];
      px[0] = static_cast<unsigned char>(255 * x / std::max(1, width - 1));
      px[1] = static_cast<unsigned char>(255 * y / std::max(1, height - 1));
      px[2] = 160;
    }
  if (!png_image_write_to_file(&image, path.c_str(), 0, pixels.data(), 0, nullptr))
    throw std::runtime_error("cannot write test PNG " + path.string());
}

namespace {

struct CaseSpec {
  std::string name;
  std::string label;
  double factor;  // response scale against the baseline (stiffer bridge: smaller)
  double stiff;   // frequency scale
};

/// Midspan history of a synthetic crossing: a quasi-static bowl plus a decaying
/// oscillation at the first frequency; v and a by central differences.
struct History {
  std::vector<double> t, w, v, a, body_z, body_a, tyre[6];
};

History make_history(int rows, double factor, double stiff, double seed_phase) {
  History h;
  const double duration = 15.0, crossing = 12.0;
  const double dt = duration / (rows - 1);
  const double f1 = 0.93 * stiff;
  for (int i = 0; i < rows; ++i) {
    const double t = i * dt;
    const double s = std::sin(std::numbers::pi * std::min(t, crossing) / crossing);
    const double osc = std::sin(2 * std::numbers::pi * f1 * t + seed_phase) * std::exp(-0.08 * t);
    h.t.push_back(t);
    h.w.push_back(factor * (-0.0055 * s + 0.0009 * osc));
    h.body_z.push_back(-0.02 + 0.004 * std::sin(2 * std::numbers::pi * 2.1 * t));
    h.body_a.push_back(0.6 * factor * std::sin(2 * std::numbers::pi * 2.1 * t + seed_phase));
    for (int k = 0; k < 6; ++k)
      h.tyre[k].push_back(60e3 + 25e3 * std::sin(2 * std::numbers::pi * (1.3 + 0.2 * k) * t));
  }
  h.v.assign(h.w.size(), 0.0);
  h.a.assign(h.w.size(), 0.0);
  for (int i = 1; i + 1 < rows; ++i) {
    h.v[i] = (h.w[i + 1] - h.w[i - 1]) / (2 * dt);
    h.a[i] = (h.w[i + 1] - 2 * h.w[i] + h.w[i - 1]) / (dt * dt);
  }
  // One sharp peak, narrower than a pixel column, that decimation must keep.
  h.a[static_cast<std::size_t>(rows * 0.4)] += 1.2 * factor;
  return h;
}

/// The first tyre's X every 0.25 s: from 40 m before the deck at 16.67 m/s.
json vehicle_track(bool study) {
  json t = json::array(), x = json::array();
  for (int i = 0; i <= 60; ++i) {
    t.push_back(0.25 * i);
    x.push_back((study ? -40.0 : -5.0) + (study ? 33.3 : 3.0) * 0.25 * i);
  }
  return {{"t_s", t}, {"x_m", x}};
}

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double absmax_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

void write_synthetic_results(const fs::path& dir, const SyntheticOptions& options) {
  fs::remove_all(dir);
  for (const char* sub : {"histories", "road", "stills", "animation", "deck-modes", "envelopes"})
    fs::create_directories(dir / sub);

  std::vector<CaseSpec> cases;
  if (options.study) {
    cases = {{"original", "Original bridge", 1.0, 1.0},
             {"steel-longitudinal-beams", "Steel longitudinal beams", 0.82, 1.06},
             {"composite-longitudinal-beams",
              options.hostile_label ? "Composite <script>alert('x')</script> & beams"
                                    : "Composite longitudinal beams",
              0.61, 1.12},
             {"deck-30cm", "Deck 0.30 m", 0.91, 1.02},
             {"deck-35cm", "Deck 0.35 m", 0.86, 1.04}};
  } else {
    cases = {{"paper-two-axle", "Two-axle vehicle on a 30 m beam", 1.0, 1.0}};
  }

  json summary;
  summary["vbi_version"] = "0.3.0";
  summary["scene"] = options.study ? "scenes/synthetic/study.toml" : "scenes/verification/x.toml";
  summary["title"] = options.study ? "Synthetic reinforcement study" : "Synthetic single case";
  if (options.study) {
    summary["baseline"] = "original";
    summary["schemes"] =
        json::array({{{"name", "longitudinal-beams"},
                      {"label", "Scheme 1: addition of longitudinal beams"},
                      {"cases", {"steel-longitudinal-beams", "composite-longitudinal-beams"}}},
                     {{"name", "deck"},
                      {"label", "Scheme 2: replacement of the deck"},
                      {"cases", {"deck-30cm", "deck-35cm"}}}});
    summary["assumptions"] = {"vehicle speed 60 km/h", "road class B"};
  }
  const std::string probe = options.study ? "main-span-centre" : "midspan";

  json base_probe;
  json jcases = json::array();
  json paper_cases = json::object();
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const auto& c = cases[ci];
    History h = make_history(options.history_rows, c.factor, c.stiff, 0.0);
    // histories/CASE.csv: t_s, probe channels, vehicle channels and one extra column.
    {
      std::ofstream out(dir / "histories" / (c.name + ".csv"));
      // The solver's column names: {vehicle}.body_*, {vehicle}.{tyre}.force_N with tyres
      // named axleN-left/right (src/simulation/src/run_case.cpp).
      static constexpr const char* kTyres[] = {"axle1-left",  "axle1-right", "axle2-left",
                                               "axle2-right", "axle3-left",  "axle3-right"};
      out << "t_s," << probe << ".w_m," << probe << ".v_m_s," << probe
          << ".a_m_s2,truck.body_z_m,truck.body_a_m_s2";
      for (const char* t : kTyres) out << ",truck." << t << ".force_N";
      out << "\n";
      for (std::size_t i = 0; i < h.t.size(); ++i) {
        out << fmt::format("{:.6f},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e}", h.t[i], h.w[i], h.v[i],
                           h.a[i], h.body_z[i], h.body_a[i]);
        for (int k = 0; k < 6; ++k) out << fmt::format(",{:.3f}", h.tyre[k][i]);
        out << "\n";
      }
    }
    json pr;
    pr["deflection_min_m"] = min_of(h.w);
    pr["deflection_max_m"] = *std::max_element(h.w.begin(), h.w.end());
    pr["velocity_absmax_m_s"] = absmax_of(h.v);
    pr["acceleration_absmax_m_s2"] = absmax_of(h.a);
    pr["deflection_static_min_m"] = -0.0055 * c.factor;
    pr["daf"] = min_of(h.w) / (-0.0055 * c.factor);
    pr["x_m"] = options.study ? 201.0 : 15.0;
    if (ci == 0) base_probe = pr;

    json jc;
    jc["name"] = c.name;
    jc["label"] = c.label;
    jc["description"] = fmt::format("Synthetic case with response factor {}", c.factor);
    json freqs = json::array(), dirs = json::array();
    for (int m = 1; m <= 10; ++m) {
      freqs.push_back(0.93 * c.stiff * (1 + 0.45 * (m - 1)));
      dirs.push_back(m % 3 == 0 ? "lateral" : m % 3 == 1 ? "vertical" : "torsional");
    }
    jc["modal"] = {{"frequencies_hz", freqs}, {"dominant_direction", dirs}, {"modes_used", 10}};
    // Deck shapes of six modes, sin(k pi x / L); in "deck-35cm" modes 2 and 3 swap places,
    // so the MAC pairing must match the baseline's mode 2 with that case's mode 3.
    {
      const double length = options.study ? 402.0 : 30.0;
      std::ofstream m(dir / "deck-modes" / (c.name + ".csv"));
      m << "x_m,mode_1,mode_2,mode_3,mode_4,mode_5,mode_6\n";
      for (int i = 0; i <= 100; ++i) {
        const double x = length * i / 100.0;
        m << fmt::format("{:.3f}", x);
        for (int k = 1; k <= 6; ++k) {
          const int shape = c.name == "deck-35cm" && (k == 2 || k == 3) ? 5 - k : k;
          m << fmt::format(",{:.6e}", 0.01 * std::sin(shape * std::numbers::pi * x / length));
        }
        m << "\n";
      }
      jc["modal"]["deck_shapes_csv"] = "deck-modes/" + c.name + ".csv";
      jc["modal"]["deck_shapes_y_m"] = -1.875;
    }
    // Envelopes (src/simulation/src/envelope.cpp's columns): a half sine per span scaled by
    // the response factor, so the worst deflection is -6 mm * factor at the main-span
    // centre (x = 201 m in the study) and the worst acceleration 0.8 m/s^2 * factor there.
    {
      const double length = options.study ? 402.0 : 30.0;
      std::ofstream e(dir / "envelopes" / (c.name + ".csv"));
      e << "x_m,w_min_m,w_max_m,a_absmax_m_s2\n";
      const std::vector<double> edges =
          options.study ? std::vector<double>{0, 127, 275, 402} : std::vector<double>{0, 30};
      for (int i = 0; i <= 200; ++i) {
        const double x = length * i / 200.0;
        std::size_t k = 0;
        while (k + 2 < edges.size() && x > edges[k + 1]) ++k;
        const double shape =
            std::sin(std::numbers::pi * (x - edges[k]) / (edges[k + 1] - edges[k]));
        const double main = options.study && k != 1 ? 0.5 : 1.0;
        e << fmt::format("{:.4f},{:.6e},{:.6e},{:.6e}\n", x, -0.006 * c.factor * main * shape,
                         0.0004 * c.factor * shape, 0.8 * c.factor * main * shape);
      }
      jc["envelope"] = {
          {"csv", "envelopes/" + c.name + ".csv"}, {"y_m", -1.875}, {"every_steps", 1}};
    }
    jc["probes"][probe] = pr;
    jc["vehicles"] = json::array(
        {{{"name", "truck"},
          {"preset", "three-axle-12dof"},
          {"mass_kg", 30000.0},
          {"dof_count", 12},
          {"speed_m_s", 16.667},
          {"body_vertical_acceleration_absmax_m_s2", absmax_of(h.body_a)},
          {"contact_losses", ci == 0 ? 2 : 0},
          {"track", vehicle_track(options.study)},
          {"contact_loss_events",
           ci == 0 ? json::array({{{"t_s", 3.2}, {"tyre", "rear-left"}, {"duration_s", 0.012}},
                                  {{"t_s", 7.9}, {"tyre", "front-right"}, {"duration_s", 0.004}}})
                   : json::array()}}});
    if (options.study && ci > 0) {
      auto red = [](double v, double b) { return 100.0 * (1 - std::abs(v) / std::abs(b)); };
      jc["reduction_vs_baseline_percent"][probe] = {
          {"deflection", red(pr["deflection_min_m"], base_probe["deflection_min_m"])},
          {"velocity", red(pr["velocity_absmax_m_s"], base_probe["velocity_absmax_m_s"])},
          {"acceleration",
           red(pr["acceleration_absmax_m_s2"], base_probe["acceleration_absmax_m_s2"])}};
    }
    if (options.study && ci > 0)
      jc["reduction_vs_baseline_realisations_percent"][probe]["acceleration"] = {
          {"mean", 12.5 * ci}, {"std", 4.0}, {"stderr", 2.3}, {"count", 3}};
    // Two bands whose mean squares add up to the total.
    jc["acceleration_spectrum"][probe] = {{"rms_m_s2", 0.05 * c.factor},
                                          {"bands", json::array({{{"from_hz", 0.0},
                                                                  {"to_hz", 2.0},
                                                                  {"rms_m_s2", 0.03 * c.factor},
                                                                  {"mean_square_share", 0.36},
                                                                  {"peak_hz", 1.7}},
                                                                 {{"from_hz", 2.0},
                                                                  {"to_hz", nullptr},
                                                                  {"rms_m_s2", 0.04 * c.factor},
                                                                  {"mean_square_share", 0.64},
                                                                  {"peak_hz", 10.4}}})}};
    // Three roughness seeds: the phase of the oscillation changes the peaks a little.
    json real;
    real["count"] = 3;
    real["seeds"] = {11, 12, 13};
    for (const char* key :
         {"deflection_min_m", "velocity_absmax_m_s", "acceleration_absmax_m_s2"}) {
      std::vector<double> values;
      for (int s = 0; s < 3; ++s) {
        History hs = make_history(600, c.factor, c.stiff, 0.7 * (s + 1));
        values.push_back(std::string(key) == "deflection_min_m"      ? min_of(hs.w)
                         : std::string(key) == "velocity_absmax_m_s" ? absmax_of(hs.v)
                                                                     : absmax_of(hs.a));
      }
      double mean = (values[0] + values[1] + values[2]) / 3, var = 0;
      for (double v : values) var += (v - mean) * (v - mean) / 2;
      real[probe][key] = {{"mean", mean}, {"std", std::sqrt(var)}, {"values", values}};
    }
    jc["realisations"] = real;
    // Comfort as the writer records it (src/simulation/src/comfort.cpp): a driver entry
    // per vehicle and a deck entry per probe; the values scale with the response factor.
    {
      const double aw = 0.52 * c.factor, peak = 0.9 * c.factor;
      const std::string reaction = aw < 0.315  ? "not uncomfortable"
                                   : aw < 0.5  ? "a little uncomfortable"
                                   : aw < 0.63 ? "a little uncomfortable to fairly uncomfortable"
                                               : "fairly uncomfortable";
      jc["comfort"] = {{"driver", json::array({{{"vehicle", "truck"},
                                                {"channel", "truck.body_a_m_s2"},
                                                {"weighting", "W_k"},
                                                {"duration_s", 15.0},
                                                {"weighted_rms_m_s2", aw},
                                                {"mtvv_m_s2", 1.3 * aw},
                                                {"vdv_m_s1_75", 1.9 * aw},
                                                {"crest_factor", 3.1},
                                                {"reaction", reaction},
                                                {"severity", aw < 0.315 ? 0
                                                             : aw < 0.5 ? 1
                                                                        : 2}}})},
                       {"deck",
                        {{probe,
                          {{"peak_m_s2", peak},
                           {"rms_1s_max_m_s2", 0.4 * peak},
                           {"en1990_limit_m_s2", 0.7},
                           {"en1990_ok", peak <= 0.7},
                           {"setra_range", peak < 0.5   ? 1
                                           : peak < 1.0 ? 2
                                                        : 3},
                           {"setra_comfort", peak < 0.5 ? "maximum comfort" : "mean comfort"}}}}}};
    }
    jc["model"] = {
        {"kind", "3d-frame"},
        {"deck_x_m", options.study ? json::array({0.0, 402.0}) : json::array({0.0, 30.0})},
        {"nodes", 1204},
        {"elements", 2310},
        {"dofs", 7224},
        {"total_mass_kg", 2.1e7 * (1 + 0.05 * (c.stiff - 1))},
        {"figures",
         json::array({{{"name", "span lengths"}, {"value", "127 + 148 + 127"}, {"unit", "m"}},
                      {{"name", "span 1"}, {"value", 127.0}, {"unit", "m"}},
                      {{"name", "span 2"}, {"value", 148.0}, {"unit", "m"}},
                      {{"name", "span 3"}, {"value", 127.0}, {"unit", "m"}},
                      {{"name", "cross beams"}, {"value", 83.0}, {"unit", ""}},
                      {{"name", "deck width"}, {"value", 24.5}, {"unit", "m"}}})},
        {"sections", json::array({{{"name", "arch-rib"},
                                   {"group", "arch"},
                                   {"EA_N", 3.1e11},
                                   {"EIy_N_m2", 4.2e11},
                                   {"EIz_N_m2", 2.2e11},
                                   {"GJ_N_m2", 1.9e11},
                                   {"mass_per_length_kg_m", 9800.0}},
                                  {{"name", "deck"},
                                   {"group", "deck"},
                                   {"EA_N", 8.0e11 * c.stiff},
                                   {"EIy_N_m2", 3.0e12 * c.stiff * c.stiff},
                                   {"EIz_N_m2", 9.0e13},
                                   {"GJ_N_m2", 5.0e11},
                                   {"mass_per_length_kg_m", 18000.0 * c.stiff}},
                                  {{"name", "deck-edge"},
                                   {"group", "deck"},
                                   {"EA_N", 4.0e11 * c.stiff},
                                   {"EIy_N_m2", 1.0e12},
                                   {"EIz_N_m2", 9.0e13},
                                   {"GJ_N_m2", 5.0e11},
                                   {"mass_per_length_kg_m", 9000.0}}})},
        {"assumptions",
         c.name == "composite-longitudinal-beams"
             ? json::array({"linear elastic", "Rayleigh damping 2% on modes 1 and 2",
                            "composite action between slab and beams (fixity factor 1.00)"})
             : json::array({"linear elastic", "Rayleigh damping 2% on modes 1 and 2"})}};
    jc["road"] = {{"class", "B"},
                  {"level", "geometric-mean"},
                  {"gd_n0_m3", 6.4e-5},
                  {"n1_per_m", 0.011},
                  {"n2_per_m", 2.83},
                  {"harmonics", 500},
                  {"seed", 11},
                  {"convention", "iso"},
                  {"waviness", 2.0},
                  {"class_gd_n0_m3", {32e-6, 64e-6, 128e-6}},
                  {"profile_csv", "road/" + c.name + ".csv"},
                  {"psd_csv", "road/" + c.name + "-psd.csv"}};
    jc["integration"] = {{"representation", "modal"},
                         {"dt_s", 0.005},
                         {"steps", 3000},
                         {"beta", 0.25},
                         {"gamma", 0.5},
                         {"modes", 10}};
    // Two stills per case at the renderer's size, so the report's size is tested on
    // realistic input; the first case also has an animation and a preview.
    {
      json stills = json::array();
      for (const char* view : {"three-quarter", "deck-close-up"}) {
        const std::string rel = "stills/" + c.name + "-" + view + ".png";
        write_test_png(dir / rel, options.still_width, options.still_width * 9 / 16);
        stills.push_back(rel);
      }
      jc["stills"] = stills;
    }
    if (ci == 0) {
      // The animation is only referenced, so a placeholder file is enough; the
      // side-by-side video stays missing to exercise the note.
      jc["animation"] = "animation/" + c.name + ".mp4";
      std::ofstream(dir / "animation" / (c.name + ".mp4")) << "placeholder";
      write_test_png(dir / "animation" / (c.name + "-preview.png"), 32, 18);
      jc["preview"] = "animation/" + c.name + "-preview.png";
    }
    jcases.push_back(jc);
    if (options.study)
      paper_cases[c.name] = {{"deflection_min_m", -0.006176 * c.factor * 1.02},
                             {"velocity_absmax_m_s", 0.0205 * c.factor},
                             {"acceleration_absmax_m_s2", 1.769 * c.factor * 0.97}};

    // Road profile and PSD: harmonic superposition, ISO amplitude a_k^2 = 2 G_d(n_k) dn.
    std::ofstream prof(dir / "road" / (c.name + ".csv"));
    prof << "station_m,left_m,right_m\n";
    const int harmonics = 200;
    const double n1 = 0.011, n2 = 2.83, dn = (n2 - n1) / harmonics;
    for (int i = 0; i < 2000; ++i) {
      const double x = i * 0.2;
      double l = 0, r = 0;
      for (int k = 0; k < harmonics; ++k) {
        const double nk = n1 + (k + 0.5) * dn;
        const double ak = std::sqrt(2 * 6.4e-5 * std::pow(nk / 0.1, -2) * dn);
        l += ak * std::cos(2 * std::numbers::pi * nk * x + 0.37 * k * k);
        r += ak * std::cos(2 * std::numbers::pi * nk * x + 0.91 * k);
      }
      prof << fmt::format("{:.2f},{:.9e},{:.9e}\n", x, l, r);
    }
    std::ofstream psd(dir / "road" / (c.name + "-psd.csv"));
    psd << "n_per_m,periodogram_m3,target_m3\n";
    for (int i = 1; i <= 400; ++i) {
      const double n = i * 2.5 / 400 + 0.0025;
      const double target = 6.4e-5 * std::pow(n / 0.1, -2);
      psd << fmt::format("{:.6e},{:.6e},{:.6e}\n", n,
                         target * (0.4 + 1.2 * std::abs(std::sin(i * 1.7))), target);
    }
  }
  summary["cases"] = jcases;
  if (options.study) {
    summary["paper_reference"] = {{"source", "Synthetic paper, Tables 4-5"},
                                  {"cases", paper_cases}};
    summary["side_by_side"] = "animation/side-by-side.mp4";
    summary["side_by_side_cases"] = {"original", "composite-longitudinal-beams"};
    summary["main_probe"] = probe;
    // The physics work's table (rendered when present): the baseline at two truck weights.
    summary["truck_weight_scaling"] = {
        {"probe", probe},
        {"rows", json::array({{{"case", "original"},
                               {"vehicle", "truck"},
                               {"weight_kN", 196.2},
                               {"deflection_min_m", -0.0055},
                               {"velocity_absmax_m_s", 0.011},
                               {"acceleration_absmax_m_s2", 0.49}},
                              {{"case", "original"},
                               {"vehicle", "truck"},
                               {"weight_kN", 353.2},
                               {"deflection_min_m", -0.0099},
                               {"velocity_absmax_m_s", 0.0198},
                               {"acceleration_absmax_m_s2", 0.88}}})},
        {"paper_deflection_min_m", -0.006176},
        {"explanation", "SYNTHETIC-WEIGHT-EXPLANATION: the deflection scales with the weight."}};
  }
  std::ofstream(dir / "summary.json") << summary.dump(2);
}

}  // namespace vbi::report::testing
