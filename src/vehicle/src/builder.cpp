#include "vbi/vehicle/builder.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "vbi/core/error.h"

namespace vbi::vehicle {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

[[noreturn]] void fail(const std::string& key, const std::string& message) {
  throw InputError(fmt::format("{}: {}", key, message));
}

// Design quantities of docs/vehicle-builder.md, before the exact tuning on the 12-DOF model.
struct Design {
  double ms = 0, xcg = 0, xp = 0, xcu = 0, a = 0, b = 0;
  double Kf = 0, Kr = 0;    // ride rates (suspension and tyres in series), N/m per axle group
  double ksf = 0, ksr = 0;  // suspension rates, N/m per axle group (both sides)
  double ktf = 0, ktr = 0;  // tyre rates, N/m per axle group (all tyres)
  double Iy = 0;            // body pitch inertia, kg m^2
  double csf = 0, csr = 0, ctf = 0, ctr = 0;  // dampers, N s/m per axle group
};

// Series split of a ride rate K into suspension k_s and tyre k_t with k_s + k_t = S
// (S = m_u w_hop^2, the hop rate): k_s k_t = K S, the tyre the stiffer root.
std::pair<double, double> split(double K, double S, const char* key) {
  const double disc = S * S - 4.0 * K * S;
  if (!(disc > 0.0))
    fail(key, fmt::format("axle hop is too low for the body bounce: the hop rate m_u w_hop^2 = "
                          "{:.4g} N/m must exceed 4 x the ride rate {:.4g} N/m",
                          S, K));
  const double kt = 0.5 * (S + std::sqrt(disc));
  return {S - kt, kt};
}

Design design(const TruckTargets& t) {
  const double g = kGravity;
  const double x2 = -t.axle_spacing_m[0], x3 = x2 - t.axle_spacing_m[1];
  const auto& W = t.axle_load_N;
  const auto& mu = t.unsprung_mass_kg;
  Design d;
  const double M = (W[0] + W[1] + W[2]) / g;
  d.ms = M - (mu[0] + mu[1] + mu[2]);
  if (!(d.ms > 0.0)) fail("unsprung_mass_kg", "the unsprung masses exceed the truck's mass");
  // Sprung weight carried at the front suspension and at the tandem's load point.
  const double Ff = W[0] - mu[0] * g, Fr = W[1] + W[2] - (mu[1] + mu[2]) * g;
  if (!(Ff > 0.0) || !(Fr > 0.0))
    fail("unsprung_mass_kg", "an axle's unsprung mass exceeds its axle load");
  const double mur = mu[1] + mu[2];
  d.xcu = (mu[1] * x2 + mu[2] * x3) / mur;
  // Moments about x = 0 on the tandem: Fr xp + mur g xcu = W2 x2 + W3 x3.
  d.xp = (W[1] * x2 + W[2] * x3 - mur * g * d.xcu) / Fr;
  if (!(d.xp < x2 && d.xp > x3))
    fail("axle_load_N",
         "the tandem load split cannot be carried by one load point between its axles");
  d.xcg = d.xp * Fr / (Ff + Fr);  // moments about the front axle: ms g xcg = Fr xp
  d.a = -d.xcg;                   // front suspension ahead of the centre of gravity
  d.b = d.xcg - d.xp;             // tandem load point behind it
  const double wb = kTwoPi * t.bounce_hz, wp = kTwoPi * t.pitch_hz;
  // Equal static deflection g / wb^2 at both ends: ride rates proportional to the sprung loads,
  // K_i = F_i wb^2 / g, decouple bounce from pitch (Ff a = Fr b makes Kf a - Kr b = 0), so
  // wb^2 = (Kf + Kr) / ms exactly and the pitch inertia follows from wp^2 = (Kf a^2 + Kr b^2) / Iy.
  d.Kf = Ff * wb * wb / g;
  d.Kr = Fr * wb * wb / g;
  d.Iy = (d.Kf * d.a * d.a + d.Kr * d.b * d.b) / (wp * wp);
  // Axle hop on a fixed body: w_hop^2 = (k_s + k_t) / m_u (Gillespie ch. 5, wheel hop).
  const double whf = kTwoPi * t.front_hop_hz, whr = kTwoPi * t.rear_hop_hz;
  std::tie(d.ksf, d.ktf) = split(d.Kf, mu[0] * whf * whf, "front_hop_hz");
  std::tie(d.ksr, d.ktr) = split(d.Kr, mur * whr * whr, "rear_hop_hz");
  // Body dampers: bounce c_f + c_r = 2 z wb ms, pitch c_f a^2 + c_r b^2 = 2 z wp Iy.
  const double z = t.body_damping_ratio;
  const double Cb = 2.0 * z * wb * d.ms, Cp = 2.0 * z * wp * d.Iy;
  const double den = d.a * d.a - d.b * d.b;
  if (z > 0.0) {
    if (std::abs(den) < 1e-6 * (d.a * d.a + d.b * d.b))
      fail("body_damping_ratio",
           "the centre of gravity is midway between the suspensions: bounce and pitch damping "
           "cannot be set apart");
    d.csf = (Cp - d.b * d.b * Cb) / den;
    d.csr = Cb - d.csf;
    if (!(d.csf >= 0.0) || !(d.csr >= 0.0))
      fail("body_damping_ratio",
           fmt::format("bounce and pitch damping {} cannot both be met with positive dampers "
                       "(front {:.4g}, rear {:.4g} N s/m)",
                       z, d.csf, d.csr));
  }
  // Axle hop damping: suspension and tyre dampers together, c_s + c_t = 2 z_a w_hop m_u.
  const double za = t.axle_damping_ratio;
  d.ctf = std::max(0.0, 2.0 * za * whf * mu[0] - d.csf);
  d.ctr = std::max(0.0, 2.0 * za * whr * mur - d.csr);
  // The tandem's own pitch (walking-beam) mode is damped by its tyre dampers alone: give it the
  // axle damping ratio as well, c_theta = 2 z_a sqrt(k_theta I_t), k_theta = sum k_t,i d_i^2,
  // with the tyre rates and dampers shared by axle load (share_i) as in make_model.
  const double share2 = W[1] / (W[1] + W[2]);
  const double d2 = x2 - d.xcu, d3 = x3 - d.xcu;
  const double arm = share2 * d2 * d2 + (1.0 - share2) * d3 * d3;
  const double It = mu[1] * d2 * d2 + mu[2] * d3 * d3;
  d.ctr = std::max(d.ctr, 2.0 * za * std::sqrt(d.ktr * arm * It) / arm);
  return d;
}

VehicleModel make_model(const TruckTargets& t, const Design& d) {
  const double x2 = -t.axle_spacing_m[0], x3 = x2 - t.axle_spacing_m[1];
  const double r = t.wheel_radius_m, yt = 0.5 * t.track_m;
  // Assumptions (docs/vehicle-builder.md): leaf springs 0.3 track from the centreline and
  // 0.25 m above the axle centre; lateral suspension rates equal to the vertical, lateral tyre
  // rates half the vertical; axle roll inertia m_u (0.45 track)^2 (wheel masses near the ends).
  const double ys = 0.3 * t.track_m, zs = r + 0.25;
  const auto& W = t.axle_load_N;
  const auto& mu = t.unsprung_mass_kg;
  const auto& box = t.body_size_m;
  VehicleModel vm;
  vm.name = t.name;
  const double h = t.cg_height_m;
  vm.bodies.push_back(
      {"body",
       d.ms,
       d.ms * (box[1] * box[1] + box[2] * box[2]) / 12.0,
       d.Iy,
       d.ms * (box[0] * box[0] + box[1] * box[1]) / 12.0,
       Eigen::Vector3d(d.xcg, 0.0, h),
       Eigen::Vector3d(box[0], box[1], box[2]),
       {BodyDof::kLateral, BodyDof::kVertical, BodyDof::kRoll, BodyDof::kPitch, BodyDof::kYaw}});
  const double roll_arm = 0.45 * t.track_m;
  vm.bodies.push_back({"front_axle",
                       mu[0],
                       mu[0] * roll_arm * roll_arm,
                       0.0,
                       0.0,
                       Eigen::Vector3d(0.0, 0.0, r),
                       Eigen::Vector3d(0.4, t.track_m + 0.3, 0.3),
                       {BodyDof::kLateral, BodyDof::kVertical, BodyDof::kRoll}});
  const double mur = mu[1] + mu[2];
  vm.bodies.push_back({"rear_tandem",
                       mur,
                       mur * roll_arm * roll_arm,
                       mu[1] * (x2 - d.xcu) * (x2 - d.xcu) + mu[2] * (x3 - d.xcu) * (x3 - d.xcu),
                       0.0,
                       Eigen::Vector3d(d.xcu, 0.0, r),
                       Eigen::Vector3d(t.axle_spacing_m[1] + 0.6, t.track_m + 0.3, 0.3),
                       {BodyDof::kLateral, BodyDof::kVertical, BodyDof::kRoll, BodyDof::kPitch}});
  for (double side : {1.0, -1.0}) {
    vm.suspensions.push_back({0, 1, Eigen::Vector3d(0.0, side * ys, zs), 0.5 * d.ksf, 0.5 * d.csf,
                              0.5 * d.ksf, 0.5 * d.csf});
    vm.suspensions.push_back({0, 2, Eigen::Vector3d(d.xp, side * ys, zs), 0.5 * d.ksr, 0.5 * d.csr,
                              0.5 * d.ksr, 0.5 * d.csr});
  }
  // Tandem tyre rates shared in proportion to the axle loads: equal tyre deflections.
  const double share2 = W[1] / (W[1] + W[2]);
  struct Axle {
    const char* name;
    int body;
    double x, kz, cz;
  };
  const Axle axles[3] = {{"axle1", 1, 0.0, d.ktf, d.ctf},
                         {"axle2", 2, x2, d.ktr * share2, d.ctr * share2},
                         {"axle3", 2, x3, d.ktr * (1.0 - share2), d.ctr * (1.0 - share2)}};
  for (const auto& ax : axles)
    for (double side : {1.0, -1.0}) {
      Tyre ty;
      ty.name = fmt::format("{}-{}", ax.name, side > 0 ? "left" : "right");
      ty.body = ax.body;
      ty.position = Eigen::Vector3d(ax.x, side * yt, 0.0);
      ty.kz = 0.5 * ax.kz;
      ty.cz = 0.5 * ax.cz;
      ty.ky = 0.25 * ax.kz;
      ty.cy = 0.5 * ax.cz;
      ty.radius = r;
      ty.width = ax.body == 1 ? 0.3 : 0.6;
      vm.tyres.push_back(ty);
    }
  return vm;
}

void check(const TruckTargets& t) {
  auto positive = [](const char* key, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) fail(key, fmt::format("must be > 0, got {}", v));
  };
  for (double w : t.axle_load_N) positive("axle_load_N", w);
  for (double s : t.axle_spacing_m) positive("axle_spacing_m", s);
  for (double m : t.unsprung_mass_kg) positive("unsprung_mass_kg", m);
  for (double s : t.body_size_m) positive("body_size_m", s);
  positive("track_m", t.track_m);
  positive("cg_height_m", t.cg_height_m);
  positive("wheel_radius_m", t.wheel_radius_m);
  positive("bounce_hz", t.bounce_hz);
  positive("pitch_hz", t.pitch_hz);
  positive("front_hop_hz", t.front_hop_hz);
  positive("rear_hop_hz", t.rear_hop_hz);
  for (auto [key, z] : {std::pair{"body_damping_ratio", t.body_damping_ratio},
                        std::pair{"axle_damping_ratio", t.axle_damping_ratio}})
    if (!(z >= 0.0 && z < 1.0)) fail(key, fmt::format("must be in [0, 1), got {}", z));
}

}  // namespace

std::array<double, 4> truck_vertical_frequencies_hz(const VehicleModel& model,
                                                    const AssembledVehicle& av) {
  (void)model;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(av.K, av.M);
  if (es.info() != Eigen::Success) throw SolverError("truck eigenvalue solve failed");
  const int dofs[4] = {av.body_dof_index[0][static_cast<int>(BodyDof::kVertical)],
                       av.body_dof_index[0][static_cast<int>(BodyDof::kPitch)],
                       av.body_dof_index[1][static_cast<int>(BodyDof::kVertical)],
                       av.body_dof_index[2][static_cast<int>(BodyDof::kVertical)]};
  std::array<double, 4> f{};
  for (int q = 0; q < 4; ++q) {
    // The mode with the largest share of its kinetic energy (phi_j^2 M_jj) in the DOF.
    double best = -1.0;
    for (int m = 0; m < av.size(); ++m) {
      const Eigen::VectorXd phi = es.eigenvectors().col(m);
      const double share =
          phi[dofs[q]] * phi[dofs[q]] * av.M(dofs[q], dofs[q]) / phi.dot(av.M * phi);
      if (share > best) {
        best = share;
        f[q] = std::sqrt(std::max(0.0, es.eigenvalues()[m])) / kTwoPi;
      }
    }
  }
  return f;
}

VehicleModel build_three_axle_truck(const TruckTargets& t) {
  check(t);
  Design d = design(t);
  const std::array<double, 4> target{t.bounce_hz, t.pitch_hz, t.front_hop_hz, t.rear_hop_hz};
  // The design formulas treat the axles as massless in the body modes and the body as fixed
  // in the hop modes; the 12-DOF model couples them a little. Newton in log space on four
  // scale factors (suspension rates, pitch inertia, front and rear tyre rates) makes the
  // 12-DOF eigenfrequencies equal the targets.
  Eigen::Vector4d p = Eigen::Vector4d::Zero();
  const Design base = d;
  auto apply = [&](const Eigen::Vector4d& q) {
    Design e = base;
    e.ksf *= std::exp(q[0]);
    e.ksr *= std::exp(q[0]);
    e.Iy *= std::exp(q[1]);
    e.ktf *= std::exp(q[2]);
    e.ktr *= std::exp(q[3]);
    return e;
  };
  auto residual = [&](const Eigen::Vector4d& q) {
    const VehicleModel vm = make_model(t, apply(q));
    const auto f = truck_vertical_frequencies_hz(vm, assemble(vm));
    Eigen::Vector4d r;
    for (int i = 0; i < 4; ++i) r[i] = std::log(f[i] / target[i]);
    return r;
  };
  Eigen::Vector4d r = residual(p);
  for (int it = 0; it < 30 && r.cwiseAbs().maxCoeff() > 1e-12; ++it) {
    Eigen::Matrix4d J;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d q = p;
      q[j] += 1e-6;
      J.col(j) = (residual(q) - r) / 1e-6;
    }
    p -= J.partialPivLu().solve(r);
    r = residual(p);
  }
  if (r.cwiseAbs().maxCoeff() > 1e-9)
    fail("bounce_hz", "the target frequencies cannot be reached together by this truck");
  return make_model(t, apply(p));
}

}  // namespace vbi::vehicle
