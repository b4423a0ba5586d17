#include "vbi/vehicle/vehicle.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cassert>
#include <cmath>

#include "vbi/core/error.h"

namespace vbi::vehicle {

namespace {

constexpr std::array<const char*, 5> kDofNames{"lateral", "vertical", "roll", "pitch", "yaw"};

int dof_slot(BodyDof d) { return static_cast<int>(d); }

std::string body_label(const VehicleModel& model, int b) {
  const auto& name = model.bodies[static_cast<std::size_t>(b)].name;
  return name.empty() ? fmt::format("bodies[{}]", b) : name;
}

[[noreturn]] void fail(const std::string& item, const std::string& message) {
  throw InputError(fmt::format("{}: {}", item, message));
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void check_non_negative(const std::string& item, const char* what, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(item, fmt::format("{} must be >= 0, got {}", what, v));
}

// Row vectors giving the lateral and vertical displacement of a point fixed to
// a body as linear functions of the vehicle DOFs (small rotations).
//
// Sign derivation: vehicle axes x forward, y left, z up; rotations roll, pitch,
// yaw are right-handed about x, y, z. A point at offset d = (dx, dy, dz) from
// the body centre moves by u = t + theta x d with t = (0, y, z) and
// theta = (roll, pitch, yaw):
//   theta x d = (pitch*dz - yaw*dy,  yaw*dx - roll*dz,  roll*dy - pitch*dx).
// Hence vertical u_z = z + dy*roll - dx*pitch (a left point rises under positive
// roll; positive pitch lowers the nose), lateral u_y = y - dz*roll + dx*yaw (a
// point above the centre moves right under positive roll; positive yaw turns
// the nose left), longitudinal u_x = pitch*dz - yaw*dy.
struct PointRows {
  Eigen::VectorXd x, y, z;
};

PointRows point_rows(const VehicleModel& model, const AssembledVehicle& av, int body,
                     const Eigen::Vector3d& point) {
  const int n = av.size();
  PointRows r{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  const auto& b = model.bodies[static_cast<std::size_t>(body)];
  const Eigen::Vector3d d = point - b.centre;
  const auto& idx = av.body_dof_index[static_cast<std::size_t>(body)];
  auto add = [](Eigen::VectorXd& row, int i, double v) {
    if (i >= 0) row(i) += v;
  };
  add(r.y, idx[dof_slot(BodyDof::kLateral)], 1.0);
  add(r.z, idx[dof_slot(BodyDof::kVertical)], 1.0);
  const int roll = idx[dof_slot(BodyDof::kRoll)];
  const int pitch = idx[dof_slot(BodyDof::kPitch)];
  const int yaw = idx[dof_slot(BodyDof::kYaw)];
  add(r.z, roll, d.y());
  add(r.z, pitch, -d.x());
  add(r.y, roll, -d.z());
  add(r.y, yaw, d.x());
  add(r.x, pitch, d.z());
  add(r.x, yaw, -d.y());
  return r;
}

void validate_bodies(const VehicleModel& model) {
  if (model.bodies.empty() && !model.moving_force)
    fail("bodies", "a vehicle needs at least one body");
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    const std::string item = fmt::format("bodies[{}]", b);
    if (!std::isfinite(body.mass) || body.mass <= 0.0)
      fail(item, fmt::format("mass must be > 0 kg, got {}", body.mass));
    if (!finite(body.centre)) fail(item, "centre must be finite");
    std::array<bool, 5> seen{};
    for (BodyDof d : body.dofs) {
      const int s = dof_slot(d);
      if (s < 0 || s >= 5) fail(item, "unknown DOF");
      if (seen[static_cast<std::size_t>(s)])
        fail(item, fmt::format("DOF '{}' listed twice", kDofNames[static_cast<std::size_t>(s)]));
      seen[static_cast<std::size_t>(s)] = true;
      auto need = [&](double inertia, const char* what) {
        if (!std::isfinite(inertia) || inertia <= 0.0)
          fail(item, fmt::format("DOF '{}' needs {} > 0 kg m^2, got {}",
                                 kDofNames[static_cast<std::size_t>(s)], what, inertia));
      };
      if (d == BodyDof::kRoll) need(body.roll_inertia, "roll_inertia");
      if (d == BodyDof::kPitch) need(body.pitch_inertia, "pitch_inertia");
      if (d == BodyDof::kYaw) need(body.yaw_inertia, "yaw_inertia");
    }
    if (!model.moving_force) {
      if (body.dofs.empty()) fail(item, "a body needs at least one DOF");
      // Without a vertical DOF the body's weight has no path to the tyres.
      if (!seen[dof_slot(BodyDof::kVertical)])
        fail(item, "needs the 'vertical' DOF: its weight must reach the tyres");
    }
  }
}

void validate_links(const VehicleModel& model) {
  const int nb = static_cast<int>(model.bodies.size());
  if (model.tyres.empty()) fail("tyres", "a vehicle needs at least one tyre");
  for (std::size_t t = 0; t < model.tyres.size(); ++t) {
    const auto& tyre = model.tyres[t];
    const std::string item = fmt::format("tyres[{}]", t);
    if (!finite(tyre.position)) fail(item, "position must be finite");
    if (model.moving_force) continue;
    if (tyre.body < 0 || tyre.body >= nb)
      fail(item, fmt::format("body index {} out of range (0..{})", tyre.body, nb - 1));
    if (!std::isfinite(tyre.kz) || tyre.kz <= 0.0)
      fail(item, fmt::format("vertical stiffness kz must be > 0 N/m, got {}", tyre.kz));
    check_non_negative(item, "cz", tyre.cz);
    check_non_negative(item, "ky", tyre.ky);
    check_non_negative(item, "cy", tyre.cy);
  }
  if (model.moving_force) return;
  for (std::size_t s = 0; s < model.suspensions.size(); ++s) {
    const auto& sp = model.suspensions[s];
    const std::string item = fmt::format("suspensions[{}]", s);
    if (sp.body_upper < 0 || sp.body_upper >= nb)
      fail(item, fmt::format("body_upper index {} out of range (0..{})", sp.body_upper, nb - 1));
    if (sp.body_lower < 0 || sp.body_lower >= nb)
      fail(item, fmt::format("body_lower index {} out of range (0..{})", sp.body_lower, nb - 1));
    if (sp.body_upper == sp.body_lower) fail(item, "body_upper and body_lower are the same body");
    if (!finite(sp.position)) fail(item, "position must be finite");
    check_non_negative(item, "kz", sp.kz);
    check_non_negative(item, "cz", sp.cz);
    check_non_negative(item, "ky", sp.ky);
    check_non_negative(item, "cy", sp.cy);
  }
}

// A DOF that no spring holds makes K singular. Scale K to unit diagonal so
// translations (m) and rotations (rad) compare, then look for a null vector.
void check_mechanism(const AssembledVehicle& av) {
  const int n = av.size();
  for (int i = 0; i < n; ++i) {
    if (!(av.K(i, i) > 0.0))
      fail(av.dof_names[static_cast<std::size_t>(i)],
           "no spring acts on this DOF: the vehicle is a mechanism");
  }
  const Eigen::VectorXd s = av.K.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd ks = s.asDiagonal() * av.K * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ks);
  if (eig.info() != Eigen::Success) throw SolverError("vehicle stiffness eigenvalue solve failed");
  if (eig.eigenvalues()(0) < 1e-10 * std::max(1.0, eig.eigenvalues()(n - 1))) {
    Eigen::Index worst = 0;
    eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
    fail(av.dof_names[static_cast<std::size_t>(worst)],
         "has no stiffness path to the ground (the vehicle is a mechanism in this DOF)");
  }
}

}  // namespace

Eigen::Vector3d body_point_displacement(const VehicleModel& model, const AssembledVehicle& av,
                                        int body, const Eigen::Vector3d& point,
                                        const Eigen::VectorXd& x) {
  assert(body >= 0 && body < static_cast<int>(model.bodies.size()));
  assert(x.size() == av.size());
  const PointRows r = point_rows(model, av, body, point);
  return {r.x.dot(x), r.y.dot(x), r.z.dot(x)};
}

AssembledVehicle assemble(const VehicleModel& model) {
  validate_bodies(model);
  validate_links(model);

  AssembledVehicle av;
  av.body_dof_index.assign(model.bodies.size(), {-1, -1, -1, -1, -1});

  if (model.moving_force) {
    if (model.constant_load.size() != model.tyres.size())
      fail("constant_load", fmt::format("needs one load per tyre ({}), got {}", model.tyres.size(),
                                        model.constant_load.size()));
    for (std::size_t t = 0; t < model.constant_load.size(); ++t) {
      const double p = model.constant_load[t];
      if (!std::isfinite(p) || p < 0.0)
        fail(fmt::format("constant_load[{}]", t), fmt::format("must be >= 0 N, got {}", p));
    }
    av.M.resize(0, 0);
    av.C.resize(0, 0);
    av.K.resize(0, 0);
    av.bz.assign(model.tyres.size(), Eigen::VectorXd());
    av.by.assign(model.tyres.size(), Eigen::VectorXd());
    av.static_load = model.constant_load;
    av.load_transfer.assign(model.tyres.size(),
                            0.0);  // forces on the road: no inertia of their own
    return av;
  }

  int n = 0;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    for (BodyDof d : model.bodies[b].dofs) {
      av.body_dof_index[b][static_cast<std::size_t>(dof_slot(d))] = n++;
      av.dof_names.push_back(fmt::format("{}.{}", body_label(model, static_cast<int>(b)),
                                         kDofNames[static_cast<std::size_t>(dof_slot(d))]));
    }
  }
  av.M = Eigen::MatrixXd::Zero(n, n);
  av.C = Eigen::MatrixXd::Zero(n, n);
  av.K = Eigen::MatrixXd::Zero(n, n);

  // Lumped rigid-body mass about the centre of mass (paper assumption 1).
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    const auto& idx = av.body_dof_index[b];
    auto put = [&](BodyDof d, double v) {
      const int i = idx[static_cast<std::size_t>(dof_slot(d))];
      if (i >= 0) av.M(i, i) = v;
    };
    put(BodyDof::kLateral, body.mass);
    put(BodyDof::kVertical, body.mass);
    put(BodyDof::kRoll, body.roll_inertia);
    put(BodyDof::kPitch, body.pitch_inertia);
    put(BodyDof::kYaw, body.yaw_inertia);
  }

  // A spring of stiffness k on the relative displacement g.x stores k (g.x)^2 / 2,
  // so it adds k g g^T to K (and c g g^T to C for its damper).
  auto add_rank1 = [](Eigen::MatrixXd& a, const Eigen::VectorXd& g, double k) {
    if (k != 0.0) a.noalias() += k * g * g.transpose();
  };
  for (const auto& sp : model.suspensions) {
    const PointRows up = point_rows(model, av, sp.body_upper, sp.position);
    const PointRows lo = point_rows(model, av, sp.body_lower, sp.position);
    const Eigen::VectorXd gz = up.z - lo.z;
    const Eigen::VectorXd gy = up.y - lo.y;
    add_rank1(av.K, gz, sp.kz);
    add_rank1(av.C, gz, sp.cz);
    add_rank1(av.K, gy, sp.ky);
    add_rank1(av.C, gy, sp.cy);
  }
  for (const auto& tyre : model.tyres) {
    const PointRows r = point_rows(model, av, tyre.body, tyre.position);
    av.bz.push_back(r.z);
    av.by.push_back(r.y);
    add_rank1(av.K, r.z, tyre.kz);
    add_rank1(av.C, r.z, tyre.cz);
    add_rank1(av.K, r.y, tyre.ky);
    add_rank1(av.C, r.y, tyre.cy);
  }
  av.main_body_vertical_dof = av.body_dof_index[0][dof_slot(BodyDof::kVertical)];

  check_mechanism(av);

  // Static equilibrium on a rigid level road: K x = f_gravity (the weight acts at
  // each centre of mass, i.e. on its vertical DOF). The tyre springs then carry
  // -kz bz.x each. Solving with the full K splits the load of statically
  // indeterminate groups (tandems) by their stiffnesses, as the real vehicle does.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const int i = av.body_dof_index[b][dof_slot(BodyDof::kVertical)];
    f(i) -= model.bodies[b].mass * kGravity;
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(av.K);
  if (ldlt.info() != Eigen::Success) throw SolverError("vehicle static solve failed");
  const Eigen::VectorXd x = ldlt.solve(f);
  for (std::size_t t = 0; t < model.tyres.size(); ++t) {
    const double load = -model.tyres[t].kz * av.bz[t].dot(x);
    if (!(load > 0.0))
      fail(fmt::format("tyres[{}]", t),
           fmt::format("static load {:.6g} N is not compressive: the wheel would lift off at "
                       "rest; check the body centres and tyre positions",
                       load));
    av.static_load.push_back(load);
  }

  // Longitudinal inertia (docs/vehicle-motion.md). The model has no longitudinal DOF, so the
  // d'Alembert force -m a at a body's centre of gravity and its reaction at the road (the
  // tyres' braking/traction forces, at height 0) form the couple -m a h about +y (h = centre
  // height above the road). It acts on the body's own pitch DOF or, for a body that cannot
  // pitch (an axle), on the main body's, through which the axle's linkage carries it.
  av.inertia_load = Eigen::VectorXd::Zero(n);
  const int main_pitch = av.body_dof_index[0][dof_slot(BodyDof::kPitch)];
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    const int own = av.body_dof_index[b][dof_slot(BodyDof::kPitch)];
    const int i = own >= 0 ? own : main_pitch;
    if (i >= 0) av.inertia_load(i) -= model.bodies[b].mass * model.bodies[b].centre.z();
  }
  const Eigen::VectorXd xa = ldlt.solve(av.inertia_load);
  for (std::size_t t = 0; t < model.tyres.size(); ++t)
    av.load_transfer.push_back(-model.tyres[t].kz * av.bz[t].dot(xa));
  return av;
}

}  // namespace vbi::vehicle
