#include "vbi/simulation/envelope.h"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "csv_number.h"
#include "envelope_kernels.h"
#include "vbi/core/atomic_file.h"

namespace vbi::simulation {

namespace {
// Steps per block: 64 columns of a 1,400-mode state are 0.36 MB per quantity (float), small
// enough to stay in cache next to the rows, large enough that the product runs at GEMM speed.
constexpr Eigen::Index kBlock = 64;
}  // namespace

DeckLine::DeckLine(const fem::Model& model, const fem::Deck& deck,
                   const coupling::BridgeRepresentation& bridge, double y, int stations)
    : y_(y) {
  if (!(deck.x_end > deck.x_start) || stations < 2) return;
  std::vector<Eigen::VectorXd> rows;
  // The deck's beams interpolated once for all the stations (the same weights bit for bit).
  const fem::DeckSampler sampler(model, deck);
  for (int i = 0; i < stations; ++i) {
    const double x = deck.x_start + (deck.x_end - deck.x_start) * i / (stations - 1);
    const auto w = sampler.weights(x, y);
    if (!w.on_deck) continue;
    x_.push_back(x);
    rows.push_back(bridge.project(w.vertical));
  }
  const Eigen::Index n = bridge.size();
  Eigen::Index nonzeros = 0;
  for (const auto& r : rows) nonzeros += (r.array() != 0.0).count();
  // Sparse only when it saves most of the work (the full FE form: a few DOFs per station).
  dense_ = nonzeros * 4 > n * static_cast<Eigen::Index>(rows.size());
  if (dense_) {
    dense_rows_.resize(n, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
      dense_rows_.col(static_cast<Eigen::Index>(i)) = rows[i].cast<float>();
    zeros_ = Eigen::VectorXf::Zero(n);
    if (kernels::stations_kernel_applies(static_cast<int>(n))) {
      const Eigen::Index padded = (dense_rows_.cols() + 15) / 16 * 16;
      dense_rows_t_ = Eigen::MatrixXf::Zero(padded, n);
      dense_rows_t_.topRows(dense_rows_.cols()) = dense_rows_.transpose();
    }
  } else {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(nonzeros));
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (Eigen::Index k = 0; k < n; ++k)
        if (rows[i][k] != 0.0) t.emplace_back(static_cast<Eigen::Index>(i), k, rows[i][k]);
    sparse_rows_t_.resize(static_cast<Eigen::Index>(rows.size()), n);
    sparse_rows_t_.setFromTriplets(t.begin(), t.end());
  }
}

void DeckLine::apply(const Eigen::Ref<const Eigen::MatrixXf>& q, Eigen::MatrixXd& out) const {
  if (dense_) {
    assert(q.rows() == dense_rows_.rows());
    out.resize(dense_rows_.cols(), q.cols());
    kernels::rows_dot_columns(static_cast<int>(q.rows()), static_cast<int>(dense_rows_.cols()),
                              dense_rows_.data(), dense_rows_.outerStride(),
                              static_cast<int>(q.cols()), q.data(), q.outerStride(), zeros_.data(),
                              out.data(), out.outerStride());
  } else {
    out.noalias() = sparse_rows_t_ * q.cast<double>();
  }
}

void DeckLine::extremes(const Eigen::Ref<const Eigen::MatrixXf>& q, float* lo, float* hi,
                        float* abs) const {
  assert(folds_extremes() && q.rows() == dense_rows_t_.cols());
  kernels::station_extremes(static_cast<int>(q.rows()), static_cast<int>(size()),
                            dense_rows_t_.data(), dense_rows_t_.outerStride(),
                            static_cast<int>(q.cols()), q.data(), q.outerStride(), lo, hi, abs);
}

EnvelopeObserver::EnvelopeObserver(const DeckLine& line, int bridge_size, long every, Envelope& out)
    : line_(line), out_(out) {
  const auto m = static_cast<std::size_t>(line.size());
  out_.x_m = line.x_m();
  out_.y_m = line.y_m();
  out_.every_steps = every;
  out_.w_min_m.assign(m, std::numeric_limits<double>::infinity());
  out_.w_max_m.assign(m, -std::numeric_limits<double>::infinity());
  out_.a_absmax_m_s2.assign(m, 0.0);
  d_.resize(bridge_size, kBlock);
  a_.resize(bridge_size, kBlock);
  if (line.folds_extremes()) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    for (auto* v : {&w_lo_, &a_lo_}) v->assign(m, kInf);
    for (auto* v : {&w_hi_, &a_hi_}) v->assign(m, -kInf);
    for (auto* v : {&w_abs_, &a_abs_}) v->assign(m, 0.0f);
  }
}

void EnvelopeObserver::on_step(const integration::StepState& s) {
  const auto nb = d_.rows();
  d_.col(used_) = s.d.head(nb).cast<float>();
  a_.col(used_) = s.a.head(nb).cast<float>();
  if (++used_ == kBlock) flush();
}

void EnvelopeObserver::flush() {
  if (used_ == 0 || line_.size() == 0) {
    used_ = 0;
    return;
  }
  // The last block may be partial: only the columns filled.
  if (line_.folds_extremes()) {
    line_.extremes(d_.leftCols(used_), w_lo_.data(), w_hi_.data(), w_abs_.data());
    line_.extremes(a_.leftCols(used_), a_lo_.data(), a_hi_.data(), a_abs_.data());
    for (std::size_t k = 0; k < w_lo_.size(); ++k) {
      out_.w_min_m[k] = w_lo_[k];
      out_.w_max_m[k] = w_hi_[k];
      out_.a_absmax_m_s2[k] = a_abs_[k];
    }
    used_ = 0;
    return;
  }
  line_.apply(d_.leftCols(used_), pw_);
  line_.apply(a_.leftCols(used_), pa_);
  // Column by column: the products are column-major, so the stations are contiguous (the
  // extremes do not depend on the order they are taken in).
  const auto m = static_cast<std::size_t>(pw_.rows());
  double* w_min = out_.w_min_m.data();
  double* w_max = out_.w_max_m.data();
  double* a_max = out_.a_absmax_m_s2.data();
  for (Eigen::Index j = 0; j < pw_.cols(); ++j) {
    const double* w = pw_.col(j).data();
    const double* a = pa_.col(j).data();
    for (std::size_t k = 0; k < m; ++k) {
      w_min[k] = std::min(w_min[k], w[k]);
      w_max[k] = std::max(w_max[k], w[k]);
      a_max[k] = std::max(a_max[k], std::abs(a[k]));
    }
  }
  used_ = 0;
}

void EnvelopeObserver::finish() { flush(); }

double largest_abs_projection(const Eigen::MatrixXf& rows, const Eigen::MatrixXf& states) {
  assert(rows.rows() == states.rows());
  const auto n = static_cast<int>(rows.rows());
  if (n == 0 || rows.cols() == 0 || states.cols() == 0) return 0.0;
  const Eigen::VectorXf zeros = Eigen::VectorXf::Zero(n);
  // A block of states at a time: the products stay in cache, not rows x all states.
  Eigen::MatrixXd out(rows.cols(), std::min(kBlock, states.cols()));
  double largest = 0.0;
  for (Eigen::Index j = 0; j < states.cols(); j += kBlock) {
    const auto cols = static_cast<int>(std::min(kBlock, states.cols() - j));
    kernels::rows_dot_columns(n, static_cast<int>(rows.cols()), rows.data(), rows.outerStride(),
                              cols, states.data() + j * states.outerStride(), states.outerStride(),
                              zeros.data(), out.data(), out.outerStride());
    largest = std::max(largest, out.leftCols(cols).cwiseAbs().maxCoeff());
  }
  return largest;
}

std::string envelope_csv(const Envelope& e) {
  // One buffer; the text of fmt::format("{:.4f},{:.6e},{:.6e},{:.6e}\n") per station.
  fmt::memory_buffer csv;
  const std::string_view header = "x_m,w_min_m,w_max_m,a_absmax_m_s2\n";
  csv.append(header.data(), header.data() + header.size());
  for (std::size_t i = 0; i < e.x_m.size(); ++i) {
    fmt::format_to(std::back_inserter(csv), FMT_COMPILE("{:.4f}"), e.x_m[i]);
    // The text of ",{:.6e}" each (csv_number.h).
    const std::size_t used = csv.size();
    csv.resize(used + 3 * (csv::kG9MaxChars + 1) + 1);
    char* at = csv.data() + used;
    for (double v : {e.w_min_m[i], e.w_max_m[i], e.a_absmax_m_s2[i]}) {
      *at++ = ',';
      at = csv::write_e6(v, at);
    }
    *at++ = '\n';
    csv.resize(static_cast<std::size_t>(at - csv.data()));
  }
  return fmt::to_string(csv);
}

void write_envelope(const std::filesystem::path& dir, const std::string& case_name,
                    const Envelope& e, nlohmann::json& case_json) {
  if (e.empty()) return;
  const std::string rel = "envelopes/" + case_name + ".csv";
  write_file_atomic(dir / rel, envelope_csv(e));
  case_json["envelope"] = {{"csv", rel}, {"y_m", e.y_m}, {"every_steps", e.every_steps}};
}

}  // namespace vbi::simulation
