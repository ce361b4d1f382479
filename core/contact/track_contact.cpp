#include "core/contact/track_contact.h"

#include <cmath>

#include "core/verify.h"

namespace rq::contact {

TrackContact::TrackContact(std::vector<WheelsetDofs> wheelsets,
                           std::shared_ptr<const WheelRail> left,
                           std::shared_ptr<const WheelRail> right, double speed_m_s)
    : ws_(std::move(wheelsets)), left_(std::move(left)), right_(std::move(right)),
      speed_(speed_m_s) {
  RQ_VERIFY(left_ && right_, "both wheel models are needed");
  RQ_VERIFY(!ws_.empty(), "a train has at least one wheelset");
}

std::string TrackContact::WheelName(int w) const {
  return ws_[w / 2].name + (w % 2 == 0 ? ".left" : ".right");
}

WheelInput TrackContact::Input(int w, const Vector& q, const Vector& v,
                               const RailMotion& rail) const {
  const WheelsetDofs& d = ws_[w / 2];
  const double s = w % 2 == 0 ? 1.0 : -1.0;
  const WheelRail& m = wheel_model(w);
  WheelInput in;
  in.dy = s * (q[d.y] + m.r0() * q[d.roll] - rail.lateral);
  in.dy_dot = s * (v[d.y] + m.r0() * v[d.roll] - rail.lateral_dot);
  in.dz = q[d.z] + s * m.b() * q[d.roll] - rail.vertical;
  in.dz_dot = v[d.z] + s * m.b() * v[d.roll] - rail.vertical_dot;
  in.roll = s * q[d.roll];
  in.roll_dot = s * v[d.roll];
  in.yaw = s * q[d.yaw];
  in.yaw_dot = s * v[d.yaw];
  in.speed_m_s = speed_;
  return in;
}

static WheelState StateOf(const double* history, int w) {
  return history ? static_cast<WheelState>(static_cast<int>(history[w])) : WheelState::kOnRail;
}

void TrackContact::AddWheelset(int i, const Vector& q, const Vector& v, const double* history,
                               Vector& f) const {
  const WheelsetDofs& d = ws_[i];
  for (int side = 0; side < 2; ++side) {
    const int w = 2 * i + side;
    const double s = side == 0 ? 1.0 : -1.0;
    WheelOutput o;
    wheel_model(w).Evaluate(Input(w, q, v), StateOf(history, w), o);
    f[d.y] += s * o.q_y;
    f[d.z] += o.q_z;
    f[d.roll] += s * o.q_roll;
    f[d.yaw] += s * o.q_yaw;
  }
}

void TrackContact::AddForce(double t, const Vector& q, const Vector& v, Vector& f) const {
  AddForceWithHistory(t, q, v, nullptr, f);
}

void TrackContact::AddForceWithHistory(double, const Vector& q, const Vector& v,
                                       const double* history, Vector& f) const {
  for (int i = 0; i < static_cast<int>(ws_.size()); ++i) AddWheelset(i, q, v, history, f);
}

void TrackContact::Jacobian(const Vector& q, const Vector& v, const double* history,
                            Triplets& dfdq, Triplets& dfdv) const {
  Vector qq = q, vv = v, fp = Vector::Zero(q.size()), fm = Vector::Zero(q.size());
  for (int i = 0; i < static_cast<int>(ws_.size()); ++i) {
    const WheelsetDofs& d = ws_[i];
    const int dofs[4] = {d.y, d.z, d.roll, d.yaw};
    for (int wrt = 0; wrt < 2; ++wrt) {
      Vector& x = wrt == 0 ? qq : vv;
      for (int c = 0; c < 4; ++c) {
        const int j = dofs[c];
        const double x0 = x[j];
        // steps: 1e-7 m (rad) on q, 1e-5 m/s on v, against contact overlaps of ~1e-4 m
        const double h = wrt == 0 ? 1e-7 : 1e-5;
        for (int r = 0; r < 4; ++r) fp[dofs[r]] = fm[dofs[r]] = 0.0;
        x[j] = x0 + h;
        AddWheelset(i, qq, vv, history, fp);
        x[j] = x0 - h;
        AddWheelset(i, qq, vv, history, fm);
        x[j] = x0;
        for (int r = 0; r < 4; ++r) {
          const double dfd = (fp[dofs[r]] - fm[dofs[r]]) / (2.0 * h);
          if (dfd != 0.0) (wrt == 0 ? dfdq : dfdv).emplace_back(dofs[r], j, dfd);
        }
      }
    }
  }
}

void TrackContact::AddJacobian(double, const Vector& q, const Vector& v, Triplets& dfdq,
                               Triplets& dfdv) const {
  Jacobian(q, v, nullptr, dfdq, dfdv);
}

void TrackContact::AddJacobianWithHistory(double, const Vector& q, const Vector& v,
                                          const double* history, Triplets& dfdq,
                                          Triplets& dfdv) const {
  Jacobian(q, v, history, dfdq, dfdv);
}

void TrackContact::InitHistory(double* history) const {
  for (int w = 0; w < num_wheels(); ++w) history[w] = static_cast<double>(WheelState::kOnRail);
}

void TrackContact::CommitHistory(double, const Vector& q, const Vector& v,
                                 double* history) const {
  for (int w = 0; w < num_wheels(); ++w) {
    const WheelState next = wheel_model(w).Next(Input(w, q, v), StateOf(history, w));
    history[w] = static_cast<double>(next);
  }
}

void TrackContact::Read(const Vector& q, const Vector& v, const double* history,
                        std::vector<WheelReading>& out) const {
  out.resize(num_wheels());
  for (int w = 0; w < num_wheels(); ++w) {
    WheelReading& r = out[w];
    r.state = StateOf(history, w);
    r.input = Input(w, q, v);
    wheel_model(w).Evaluate(r.input, r.state, r.output);
  }
}

}  // namespace rq::contact
