#include "vbi/coupling/vbi_group.h"

#include <fmt/format.h>

#include "modal_kernels.h"
#include "vbi/core/error.h"
#include "vbi/coupling/modal_bridge.h"

namespace vbi::coupling {

VbiGroup::VbiGroup(const fem::Model& model, const fem::Deck& deck,
                   const BridgeRepresentation& bridge, const std::vector<VehicleInstance>& vehicles,
                   const std::vector<std::shared_ptr<const road::Profile>>& roads,
                   std::vector<std::string> names)
    : names_(std::move(names)) {
  if (roads.empty()) throw Error("a lockstep group needs at least one member");
  for (const auto& road : roads)
    members_.push_back(std::make_unique<VbiSystem>(model, deck, bridge, vehicles, road));
  factor_.size_for(members_.front()->channels_.count());
  products_.reserve(roads.size());
  loads_.reserve(roads.size());
  free_.reserve(roads.size());
  member_d_.reserve(roads.size());
  member_v_.reserve(roads.size());
  member_a0_.reserve(roads.size());
  out_.reserve(roads.size());
}

std::string VbiGroup::member_name(int r) const {
  const auto k = static_cast<std::size_t>(r);
  return k < names_.size() ? names_[k] : fmt::format("member {}", r);
}

void VbiGroup::set_convective_damping(bool on) {
  for (auto& m : members_) m->set_convective_damping(on);
}

void VbiGroup::solve_accelerations(double t, const integration::StepCoefficients& c,
                                   const std::vector<int>& live, const Vector* const* d_pred,
                                   const Vector* const* v_pred, Vector* const* a) {
  VbiSystem& lead = *members_.front();
  // The leader's geometry is advanced even when it has diverged itself: the others read it.
  lead.prepare_step(c.beta_dt2, c.gamma_dt);
  const Vector* dinv = lead.factors_.bridge->inverse_diagonal();
  const ModalBridge* modal = lead.modal_;
  if (!dinv || !modal) {
    for (const int r : live) member(r).solve_acceleration(t, c, *d_pred[r], *v_pred[r], *a[r]);
    return;
  }
  const int nb = lead.bridge_size_, nc = lead.channels_.count();
  // Per member, as VbiSystem::solve_acceleration: a_b0 in one pass, then its products with
  // the rows U, which the leader's channels evaluate once for all (TyreChannels::update).
  // Where the sweep reads the members interleaved, the pass that forms a_b0 lays them out.
  const int nlive = static_cast<int>(live.size());
  const bool blocks = kernels::member_blocks_apply(nlive);
  products_.clear();
  member_d_.clear();
  member_v_.clear();
  member_a0_.clear();
  for (const int r : live) {
    VbiSystem& m = member(r);
    m.prepare_step(c.beta_dt2, c.gamma_dt);
    const Vector& dp = *d_pred[r];
    const Vector& vp = *v_pred[r];
    if (blocks) {
      member_d_.push_back(dp.data());
      member_v_.push_back(vp.data());
      member_a0_.push_back(m.X_.col(2).data());
    } else {
      kernels::load_free_acceleration(nb, dinv->data(), modal->damping_diagonal().data(),
                                      modal->stiffness_diagonal().data(), dp.data(), vp.data(),
                                      m.X_.col(2).data());
    }
    TyreChannels::RowProducts rp;
    rp.d = dp.data();
    rp.v = vp.data();
    rp.a = m.X_.col(2).data();
    rp.ud = m.Ud_.data();
    rp.uv = m.Uv_.data();
    rp.ua = m.Uab0_.data();
    rp.us = m.Uslope_d_.data();
    products_.push_back(rp);
  }
  if (blocks) {
    const auto size = kernels::member_blocks_size(nb, nlive);
    if (blocks_.size() < size) blocks_ = Vector::Zero(size);
    kernels::load_free_blocks(nb, dinv->data(), modal->damping_diagonal().data(),
                              modal->stiffness_diagonal().data(), nlive, member_d_.data(),
                              member_v_.data(), member_a0_.data(), blocks_.data());
  }
  lead.channels_.update(t, lead.convective_, products_.data(), nlive,
                        blocks ? blocks_.data() : nullptr);
  // G = U^T A^-1 U depends on the positions only: the leader's serves every member.
  lead.modal_influence(*dinv);
  const auto U = lead.channels_.U();
  ++epoch_;  // this step's active-set elimination is shared by the members that agree on it
  loads_.clear();
  free_.clear();
  out_.clear();
  for (const int r : live) {
    VbiSystem& m = member(r);
    if (&m != &lead) m.channels_.follow(lead.channels_);
    const Vector& dp = *d_pred[r];
    const Vector& vp = *v_pred[r];
    m.channel_kinematics(dp, vp, true);
    m.contact_forces(t, c.beta_dt2, c.gamma_dt, dp, vp, lead.G_, factor_, epoch_);
    m.vehicle_acceleration(*a[r]);
    loads_.push_back(m.wf_.data());
    free_.push_back(m.X_.col(2).data());
    out_.push_back(a[r]->data());
  }
  // a_b = a_b0 - A^-1 U wf for every member in one pass over U.
  kernels::subtract_channel_loads_shared(nb, nc, U.data(), U.outerStride(),
                                         static_cast<int>(out_.size()), loads_.data(), dinv->data(),
                                         free_.data(), out_.data());
}

}  // namespace vbi::coupling
