// core/contact/track_contact.h: every wheel of a train against a track, as one force term
// of the train's SecondOrderSystem (wheel_rail.h does one wheel).
//
// each wheelset has 4 DOFs (lateral y, vertical z, roll, yaw: global axes, x along the
// track, y to the left, z up) and two wheels, left (at y = +b) and right (y = -b). a wheel
// sees its rail in the rail-local frame of wheel_rail.h: for the left wheel that frame is
// the global one, for the right wheel y, roll and yaw change sign (side s = -1):
//   dy = s (y + r0 roll - y_rail),   dz = z + s b roll - z_rail,   roll_l = s roll,
//   yaw_l = s yaw,
// and the wheel's generalised forces (rail-local) map back as
//   Q_y = s q_y,  Q_z = q_z,  Q_roll = s q_roll,  Q_yaw = s q_yaw.
// the rails here are rigid and fixed: with q measured relative to the moving ground,
// a uniform ground motion enters as the inertia load -M iota ug'' of the train
// (SupportExcitation), which is what a rigid track carried by the ground does to it.
//
// history: one variable per wheel, its WheelState (derailment and deviation are for good),
// updated in CommitHistory from the end-of-step state. the Jacobian is by central
// differences over each wheelset's own 4 + 4 DOFs (documented approximation: contact and
// creep forces are not differentiated analytically); switching functions: none (the exact
// integrator's iteration and the step size carry the contact onset).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/contact/wheel_rail.h"
#include "core/second_order_system.h"

namespace rq::contact {

struct WheelsetDofs {
  std::string name;        // "car1.ws1"
  int y = -1, z = -1, roll = -1, yaw = -1;
};

// the rail under a wheel, global axes: the lateral (+y) and vertical (+z) displacement of
// the rail head relative to the ground and their rates (zero for the fixed rails of this
// term; the train-structure coupling, core/coupled/train_structure_contact.h, fills them
// from the structure's modes).
struct RailMotion {
  double lateral = 0.0, vertical = 0.0, lateral_dot = 0.0, vertical_dot = 0.0;
};

struct WheelReading {      // one wheel at one instant
  WheelState state = WheelState::kOnRail;
  WheelInput input;        // rail-local kinematics
  WheelOutput output;      // rail-local forces and flags
};

class TrackContact final : public ForceTerm {
 public:
  // left and right: the two wheels' models (the right one in its own mirrored frame);
  // speed V (m/s) for the creepages.
  TrackContact(std::vector<WheelsetDofs> wheelsets, std::shared_ptr<const WheelRail> left,
               std::shared_ptr<const WheelRail> right, double speed_m_s);

  std::string Name() const override { return "wheel_rail_contact"; }
  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override;
  void AddForceWithHistory(double t, const Vector& q, const Vector& v, const double* history,
                           Vector& f) const override;
  bool HasJacobian() const override { return true; }
  void AddJacobian(double t, const Vector& q, const Vector& v, Triplets& dfdq,
                   Triplets& dfdv) const override;
  void AddJacobianWithHistory(double t, const Vector& q, const Vector& v,
                              const double* history, Triplets& dfdq,
                              Triplets& dfdv) const override;
  int HistorySize() const override { return 2 * static_cast<int>(ws_.size()); }
  void InitHistory(double* history) const override;
  void CommitHistory(double t, const Vector& q, const Vector& v, double* history) const override;

  int num_wheels() const { return 2 * static_cast<int>(ws_.size()); }
  // wheel w = 2 i (left) or 2 i + 1 (right) of wheelset i; name "car1.ws1.left".
  std::string WheelName(int w) const;
  const std::vector<WheelsetDofs>& wheelsets() const { return ws_; }
  const WheelRail& wheel_model(int w) const { return w % 2 == 0 ? *left_ : *right_; }
  double speed() const { return speed_; }
  // every wheel's kinematics, forces and flags at (q, v) with `history` (nullptr: virgin).
  void Read(const Vector& q, const Vector& v, const double* history,
            std::vector<WheelReading>& out) const;
  // wheel w's rail-local kinematics at train state (q, v) over a rail that moves by `rail`:
  //   dy = s (y + r0 roll - u_rail,y),  dz = z + s b roll - u_rail,z  (rates alike).
  WheelInput Input(int w, const Vector& q, const Vector& v, const RailMotion& rail = {}) const;

 private:
  // adds wheelset i's generalised forces (both wheels) to f.
  void AddWheelset(int i, const Vector& q, const Vector& v, const double* history,
                   Vector& f) const;
  void Jacobian(const Vector& q, const Vector& v, const double* history, Triplets& dfdq,
                Triplets& dfdv) const;

  std::vector<WheelsetDofs> ws_;
  std::shared_ptr<const WheelRail> left_, right_;
  double speed_;
};

}  // namespace rq::contact
