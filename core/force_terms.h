// core/force_terms.h: the simplest force terms: constant loads and a unilateral gap
// spring (the contact element of seed §6.1, Fig. 6).
#pragma once

#include <functional>

#include "core/second_order_system.h"

namespace rq {

// f += load (n), independent of t, q, v. gravity on a unit mass is load = {g}.
class ConstantForce final : public ForceTerm {
 public:
  explicit ConstantForce(Vector load) : load_(std::move(load)) {}
  std::string Name() const override { return "constant"; }
  // a plain loop: Eigen's vectorised += costs ~30 instructions of set-up on one dof
  void AddForce(double, const Vector&, const Vector&, Vector& f) const override {
    const double* l = load_.data();
    double* out = f.data();
    for (Eigen::Index i = 0, n = load_.size(); i < n; ++i) out[i] += l[i];
  }
  bool HasJacobian() const override { return true; }
  bool HasScalarForm() const override { return load_.size() == 1; }
  bool IsConstant() const override { return true; }
  double AddForce1(double t, double q, double v, const double* h, double f) const override {
    return load_.size() == 1 ? f + load_[0] : ForceTerm::AddForce1(t, q, v, h, f);
  }
  void Switches1(double, double, double, const double*, double*) const override {}

 private:
  Vector load_;
};

// a spring of stiffness k on dof i that acts only when q_i exceeds the gap:
//   f_i += -k (q_i - gap)   if q_i > gap,   0 otherwise.
// switching function s = q_i - gap.
class GapSpring final : public ForceTerm {
 public:
  GapSpring(int dof, double stiffness_N_per_m, double gap_m)
      : dof_(dof), k_(stiffness_N_per_m), gap_(gap_m) {}
  std::string Name() const override { return "gap_spring"; }
  void AddForce(double, const Vector& q, const Vector&, Vector& f) const override {
    const double pen = q[dof_] - gap_;
    if (pen > 0.0) f[dof_] -= k_ * pen;
  }
  bool HasJacobian() const override { return true; }
  void AddJacobian(double, const Vector& q, const Vector&, Triplets& dfdq,
                   Triplets&) const override {
    if (q[dof_] - gap_ > 0.0) dfdq.emplace_back(dof_, dof_, -k_);
  }
  int NumSwitches() const override { return 1; }
  void Switches(double, const Vector& q, const Vector&, double* s) const override {
    s[0] = q[dof_] - gap_;
  }
  bool HasScalarForm() const override { return dof_ == 0; }
  double AddForce1(double, double q, double, const double*, double f) const override {
    const double pen = q - gap_;
    if (pen > 0.0) f -= k_ * pen;
    return f;
  }
  void Switches1(double, double q, double, const double*, double* s) const override {
    s[0] = q - gap_;
  }
  int dof() const { return dof_; }
  double stiffness() const { return k_; }
  double gap() const { return gap_; }

 private:
  int dof_;
  double k_, gap_;
};

// uniform support excitation as effective loads (Chopra (2012) §13.1):
//   f += pattern ug''(t),   pattern = -M iota (full model, n) or -phi^T M iota (modal),
// with iota the influence vector of the excited direction; q is then measured relative
// to the moving ground. f does not depend on q or v (zero Jacobian).
class SupportExcitation final : public ForceTerm {
 public:
  SupportExcitation(Vector pattern, std::function<double(double)> ground_acceleration_m_s2)
      : pattern_(std::move(pattern)), ug_(std::move(ground_acceleration_m_s2)) {}
  std::string Name() const override { return "support_excitation"; }
  void AddForce(double t, const Vector&, const Vector&, Vector& f) const override {
    f += pattern_ * ug_(t);
  }
  bool HasJacobian() const override { return true; }
  bool HasScalarForm() const override { return pattern_.size() == 1; }
  double AddForce1(double t, double, double, const double*, double f) const override {
    return f + pattern_[0] * ug_(t);
  }
  void Switches1(double, double, double, const double*, double*) const override {}

 private:
  Vector pattern_;
  std::function<double(double)> ug_;
};

}  // namespace rq
