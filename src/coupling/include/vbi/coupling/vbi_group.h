#pragma once
// The road realisations of one case as a lockstep group (issue 11): the same bridge, vehicles,
// speeds, time step and step count, only the road differs, so at every step every tyre stands
// at the same place in all of them. The group integrates its members step by step together
// (integration::integrate_lockstep) and does once per step what depends on the tyres'
// positions only: the contact geometry (which deck interval, the cubic coefficients), the
// bridge rows U of the channels (Horner), the influence G = U^T A^-1 U and its blocks. Each
// member's own products with U (U^T d, U^T v, U^T a_b0, the slope's), its contact forces,
// active set and loss log are its own. Per member the arithmetic is that of its
// VbiSystem::solve_acceleration, sum for sum, so its results are bit for bit those of a run
// of its own.
//
// Sharing needs a modal bridge (diagonal effective operator, rows evaluated by the channels);
// for another form each member simply steps on its own.
#include <memory>
#include <string>
#include <vector>

#include "vbi/coupling/vbi_system.h"
#include "vbi/integration/newmark.h"

namespace vbi::coupling {

class VbiGroup : public integration::LockstepSystem {
 public:
  /// One member per road (a null road: smooth), all on `bridge` with copies of `vehicles`;
  /// names[r] (optional) says who member r is in a divergence message. The model, deck and
  /// bridge must outlive the group.
  VbiGroup(const fem::Model& model, const fem::Deck& deck, const BridgeRepresentation& bridge,
           const std::vector<VehicleInstance>& vehicles,
           const std::vector<std::shared_ptr<const road::Profile>>& roads,
           std::vector<std::string> names = {});

  int members() const override { return static_cast<int>(members_.size()); }
  VbiSystem& member(int r) override { return *members_[static_cast<std::size_t>(r)]; }
  const VbiSystem& member(int r) const { return *members_[static_cast<std::size_t>(r)]; }
  void solve_accelerations(double t, const integration::StepCoefficients& c,
                           const std::vector<int>& live, const Vector* const* d_pred,
                           const Vector* const* v_pred, Vector* const* a) override;
  std::string member_name(int r) const override;
  /// VbiSystem::set_convective_damping for every member.
  void set_convective_damping(bool on);

 private:
  std::vector<std::unique_ptr<VbiSystem>> members_;  ///< [0] also holds the shared geometry
  std::vector<std::string> names_;
  std::vector<TyreChannels::RowProducts> products_;  ///< per live member, sized once
  /// Per live member: its channel loads W + F, its a_b0 and its acceleration (sized once).
  std::vector<const double*> loads_, free_;
  std::vector<double*> out_;
  /// Per live member: d~, v~ and where a_b0 goes, for kernels::load_free_blocks (sized once),
  /// and the layout it fills for the row sweep (sized on first use, 64-byte aligned).
  std::vector<const double*> member_d_, member_v_;
  std::vector<double*> member_a0_;
  Vector blocks_;
  /// The active-set elimination of the current step (VbiSystem::ForceFactor), made by the
  /// first member that needs it and reused by those with the same active set.
  VbiSystem::ForceFactor factor_;
  long epoch_ = 0;  ///< solve_accelerations' calls
};

}  // namespace vbi::coupling
