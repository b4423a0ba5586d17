// ISO 2631-1 weightings and exposure values against the standard's tables and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vbi/simulation/comfort.h"

namespace vbi::simulation::comfort {
namespace {

constexpr double kPi = std::numbers::pi;

// ISO 2631-1:1997 Table 3 (weighting factors x 1000 at one-third-octave centres). The
// table is rounded to three digits and the Annex A filter is its definition, so 1.5 %
// allows the rounding and no more (a wrong Q or corner moves these by 5-50 %).
TEST(Comfort, WkGainMatchesIso2631Table3) {
  const double table[][2] = {{0.5, 0.418}, {1.0, 0.482}, {2.0, 0.531},  {4.0, 0.967},
                             {5.0, 1.039}, {8.0, 1.036}, {16.0, 0.768}, {31.5, 0.405}};
  for (const auto& [f, w] : table)
    EXPECT_NEAR(std::abs(weighting_response(Weighting::kWk, f)), w, 0.015 * w) << f << " Hz";
}

TEST(Comfort, WdGainMatchesIso2631Table3) {
  const double table[][2] = {{0.5, 0.853}, {1.0, 1.011}, {2.0, 0.890}, {4.0, 0.512}, {16.0, 0.125}};
  for (const auto& [f, w] : table)
    EXPECT_NEAR(std::abs(weighting_response(Weighting::kWd, f)), w, 0.015 * w) << f << " Hz";
}

TEST(Comfort, WeightingsBlockDcAndFallAboveTheBand) {
  EXPECT_EQ(std::abs(weighting_response(Weighting::kWk, 0.0)), 0.0);
  EXPECT_LT(std::abs(weighting_response(Weighting::kWk, 400.0)), 0.01);
  EXPECT_LT(std::abs(weighting_response(Weighting::kWd, 400.0)), 0.002);
}

// A steady sine of amplitude A at f: a_w = A |W(f)| / sqrt 2, and the VDV is
// A |W(f)| (3 T / 8)^(1/4) because the mean of sin^4 is 3/8 (ISO 2631-1 Eq. 5).
TEST(Comfort, SineThroughWkGivesTheClosedFormRmsAndVdv) {
  const double dt = 1.0 / 256, f = 4.0, amp = 0.8, duration = 40.0;
  std::vector<double> a;
  for (int i = 0; i < static_cast<int>(duration / dt); ++i)
    a.push_back(amp * std::sin(2 * kPi * f * i * dt));
  const std::vector<double> aw = weigh(Weighting::kWk, a, dt);
  const double gain = std::abs(weighting_response(Weighting::kWk, f));
  // Drop the first and last 5 s, where the filter starts and the record ends.
  std::vector<double> steady(aw.begin() + 5 * 256, aw.end() - 5 * 256);
  const Exposure e = exposure(steady, dt);
  EXPECT_NEAR(e.rms_m_s2, amp * gain / std::sqrt(2.0), 0.005 * amp * gain);
  EXPECT_NEAR(e.vdv_m_s175, amp * gain * std::pow(3.0 * 30.0 / 8.0, 0.25), 0.01 * amp * gain);
  EXPECT_NEAR(e.mtvv_m_s2, amp * gain / std::sqrt(2.0), 0.01 * amp * gain);
  EXPECT_NEAR(e.crest_factor, std::sqrt(2.0), 0.02);
}

TEST(Comfort, RunningRmsFindsTheOneSecondBurst) {
  // 10 s of quiet with a 1 s burst of amplitude 2 at 10 Hz: MTVV = 2 / sqrt 2, and the
  // overall RMS is diluted by sqrt(1/10).
  const double dt = 0.001;
  std::vector<double> a(10000, 0.0);
  for (int i = 4000; i < 5000; ++i) a[i] = 2.0 * std::sin(2 * kPi * 10 * i * dt);
  EXPECT_NEAR(max_running_rms(a, dt, 1.0), std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(exposure(a, dt).rms_m_s2, std::sqrt(2.0) * std::sqrt(0.1), 1e-3);
}

TEST(Comfort, ReactionsFollowAnnexC) {
  EXPECT_EQ(iso2631_reaction(0.2).severity, 0);
  EXPECT_EQ(iso2631_reaction(0.2).text, "not uncomfortable");
  EXPECT_EQ(iso2631_reaction(0.4).text, "a little uncomfortable");
  // The ranges overlap: 0.55 m/s^2 is both "a little" and "fairly" uncomfortable.
  EXPECT_EQ(iso2631_reaction(0.55).text, "a little uncomfortable to fairly uncomfortable");
  EXPECT_EQ(iso2631_reaction(0.55).severity, 2);
  EXPECT_EQ(iso2631_reaction(3.0).severity, 5);
  EXPECT_EQ(setra_vertical_range(0.3), 1);
  EXPECT_EQ(setra_vertical_range(0.7), 2);
  EXPECT_EQ(setra_vertical_range(1.7), 3);
  EXPECT_EQ(setra_vertical_range(3.0), 4);
}

TEST(Comfort, JsonNamesVehiclesAndProbesFromTheColumns) {
  History h;
  h.columns = {"t_s",
               "mid.w_m",
               "mid.v_m_s",
               "mid.a_m_s2",
               "truck.body_z_m",
               "truck.body_a_m_s2",
               "truck.axle1-left.force_N"};
  const double dt = 0.01;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * dt;
    h.rows.push_back(
        {t, 0, 0, 0.9 * std::sin(2 * kPi * 3 * t), 0, 0.5 * std::sin(2 * kPi * 8 * t), 5e4});
  }
  const auto j = comfort_json(h);
  ASSERT_TRUE(j.is_object());
  ASSERT_EQ(j["driver"].size(), 1u);
  EXPECT_EQ(j["driver"][0]["vehicle"], "truck");
  const double gain8 = std::abs(weighting_response(Weighting::kWk, 8.0));
  EXPECT_NEAR(j["driver"][0]["weighted_rms_m_s2"].get<double>(), 0.5 * gain8 / std::sqrt(2.0),
              0.03 * 0.5 * gain8);
  ASSERT_TRUE(j["deck"].contains("mid"));
  EXPECT_NEAR(j["deck"]["mid"]["peak_m_s2"].get<double>(), 0.9, 1e-3);
  EXPECT_FALSE(j["deck"]["mid"]["en1990_ok"].get<bool>());  // 0.9 > 0.7 m/s^2
  EXPECT_EQ(j["deck"]["mid"]["setra_range"], 2);
  EXPECT_FALSE(j["deck"].contains("truck.body"));
}

}  // namespace
}  // namespace vbi::simulation::comfort
