#pragma once
// Envelopes along the deck: per station of the loaded lane, the extremes of the vertical
// deflection and acceleration over a crossing (docs/results-format.md,
// `envelopes/CASE.csv`). Recorded by an observer at the history cadence, so the solver loop
// knows nothing of it.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vbi/coupling/bridge_representation.h"
#include "vbi/fem/deck.h"
#include "vbi/fem/model.h"
#include "vbi/integration/newmark.h"

namespace vbi::simulation {

/// The extremes at each station, over the steps the observer saw.
struct Envelope {
  std::vector<double> x_m;            ///< stations, global X (m), ascending
  double y_m = 0;                     ///< lateral position of the line (m)
  long every_steps = 0;               ///< cadence the extremes were sampled at (steps)
  std::vector<double> w_min_m;        ///< most negative vertical displacement (m)
  std::vector<double> w_max_m;        ///< largest vertical displacement (m)
  std::vector<double> a_absmax_m_s2;  ///< largest |vertical acceleration| (m/s^2)
  bool empty() const { return x_m.empty(); }
};

/// Stations along a deck line and their rows in the bridge's coordinates: the vertical
/// displacement at station i is rows.col(i) . q. Built once per case, then only read.
class DeckLine {
 public:
  DeckLine() = default;
  /// `stations` equally spaced points from deck.x_start to deck.x_end at lateral `y`
  /// (points off the deck are dropped).
  DeckLine(const fem::Model& model, const fem::Deck& deck,
           const coupling::BridgeRepresentation& bridge, double y, int stations);
  const std::vector<double>& x_m() const { return x_; }
  double y_m() const { return y_; }
  Eigen::Index size() const { return static_cast<Eigen::Index>(x_.size()); }
  /// out (stations x k) = rows^T * q (bridge size x k).
  void apply(const Eigen::Ref<const Eigen::MatrixXf>& q, Eigen::MatrixXd& out) const;
  /// Whether extremes() is available: few modes, the rows kept transposed.
  bool folds_extremes() const { return dense_rows_t_.size() > 0; }
  /// The same products as apply(), bit for bit, folded into per-station extremes over the
  /// k columns (size() floats each): lo = min(lo, w), hi = max(hi, w), abs = max(abs, |w|).
  void extremes(const Eigen::Ref<const Eigen::MatrixXf>& q, float* lo, float* hi, float* abs) const;

 private:
  std::vector<double> x_;
  double y_ = 0;
  // A modal bridge gives dense rows (every mode moves every station: all 874 modes of the
  // coarse arch do); a full FE bridge gives a few DOFs per station. One of the two is used.
  // The dense product is the envelope's whole cost, so it runs in single precision (twice
  // the SIMD width; 7 significant digits are far more than an envelope plot or table shows)
  // and through a kernel compiled for the machine's vector width (envelope_kernels.h).
  bool dense_ = true;
  Eigen::MatrixXf dense_rows_;  ///< bridge size x stations
  // With few modes, the same rows transposed (stations padded to a multiple of 16 with zero
  // rows) for the kernel that puts stations side by side in the vector lanes; empty if the
  // tile kernel is used (kernels::stations_kernel_applies).
  Eigen::MatrixXf dense_rows_t_;               ///< padded stations x bridge size
  Eigen::VectorXf zeros_;                      ///< bridge size zeros: the kernel's padding
  Eigen::SparseMatrix<double> sparse_rows_t_;  ///< stations x bridge size
};

/// Subscribes to the time loop: buffers the bridge part of the state and projects it onto
/// the deck line a block of steps at a time (one matrix product per block instead of one
/// matrix-vector product per step: the rows are read from memory once per block).
/// Call finish() after the integration to flush the last block.
class EnvelopeObserver : public integration::StepObserver {
 public:
  EnvelopeObserver(const DeckLine& line, int bridge_size, long every, Envelope& out);
  void on_step(const integration::StepState& s) override;
  void finish();

 private:
  void flush();
  const DeckLine& line_;
  Envelope& out_;
  Eigen::MatrixXf d_, a_;    ///< bridge size x block
  Eigen::MatrixXd pw_, pa_;  ///< stations x block
  // With DeckLine::folds_extremes, the extremes so far in single precision (the products'
  // own; widened to double exactly) instead of pw_ and pa_. Unused ones are scratch.
  std::vector<float> w_lo_, w_hi_, w_abs_, a_lo_, a_hi_, a_abs_;
  Eigen::Index used_ = 0;
};

/// The largest |r_i . q_j| over the columns r_i of `rows` and q_j of `states` (both the
/// bridge's size tall): e.g. the deck's largest vertical displacement over a run's stored
/// states, which sets the renderer's automatic amplification. The products run in single
/// precision through the envelope's kernel (relative error about 1e-6 of the terms' sum),
/// some ten times faster than a double-precision Eigen product on the baseline target.
double largest_abs_projection(const Eigen::MatrixXf& rows, const Eigen::MatrixXf& states);

/// `x_m,w_min_m,w_max_m,a_absmax_m_s2`, one row per station.
std::string envelope_csv(const Envelope& e);

/// Writes `dir/envelopes/CASE.csv` and adds `envelope` to the case's summary object.
void write_envelope(const std::filesystem::path& dir, const std::string& case_name,
                    const Envelope& e, nlohmann::json& case_json);

}  // namespace vbi::simulation
