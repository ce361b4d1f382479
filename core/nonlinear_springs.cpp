// core/nonlinear_springs.cpp: the laws of nonlinear_springs.h. the hysteretic return
// mapping is Simo & Hughes (1998) §1.3.2 (kinematic hardening) with the isotropic
// modulus set to zero.
#include "core/nonlinear_springs.h"

#include <cmath>
#include <sstream>

#include "core/verify.h"

namespace rq {
namespace {

[[noreturn]] void Refuse(const std::string& name, const char* field, double value,
                         const char* expected) {
  std::ostringstream os;
  os.precision(10);
  os << name << ": " << field << " = " << value << " is out of range: expected " << expected;
  throw InputError(os.str());
}

void CheckParameters(const std::string& name, const SpringParameters& p, bool hysteretic) {
  if (!(p.stiffness_N_per_m > 0.0) || !std::isfinite(p.stiffness_N_per_m))
    Refuse(name, "stiffness_N_per_m", p.stiffness_N_per_m, "k1 > 0");
  if (!(p.yield_force_N > 0.0) || !std::isfinite(p.yield_force_N))
    Refuse(name, "yield_force_N", p.yield_force_N, "F_y > 0");
  if (!(p.post_yield_stiffness_N_per_m >= 0.0) || !std::isfinite(p.post_yield_stiffness_N_per_m))
    Refuse(name, "post_yield_stiffness_N_per_m", p.post_yield_stiffness_N_per_m, "k2 >= 0");
  if (hysteretic && !(p.post_yield_stiffness_N_per_m < p.stiffness_N_per_m))
    Refuse(name, "post_yield_stiffness_N_per_m", p.post_yield_stiffness_N_per_m,
           "k2 < k1 (a hardening stiffness below stiffness_N_per_m)");
  if (!(p.damping_N_s_per_m >= 0.0) || !std::isfinite(p.damping_N_s_per_m))
    Refuse(name, "damping_N_s_per_m", p.damping_N_s_per_m, "c >= 0");
}

inline int Sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

double DeformationMap::Dot(const Vector& x) const {
  double d = 0.0;
  for (size_t k = 0; k < index.size(); ++k) d += weight[k] * x[index[k]];
  return d;
}

DeformationSpring::DeformationSpring(std::string name, DeformationMap g, double damping_N_s_per_m)
    : name_(std::move(name)), g_(std::move(g)), c_(damping_N_s_per_m) {
  RQ_VERIFY(g_.index.size() == g_.weight.size(),
            name_ << ": map has " << g_.index.size() << " indices, " << g_.weight.size()
                  << " weights");
  for (int i : g_.index)
    RQ_VERIFY(i >= 0 && i < g_.size, name_ << ": map index " << i << " not in 0.." << g_.size - 1);
  if (!(c_ >= 0.0) || !std::isfinite(c_)) Refuse(name_, "damping_N_s_per_m", c_, "c >= 0");
}

void DeformationSpring::ApplyForce(double force_N, Vector& f) const {
  for (size_t k = 0; k < g_.index.size(); ++k) f[g_.index[k]] -= g_.weight[k] * force_N;
}

void DeformationSpring::ApplyTangent(double k_t, double c_t, Triplets& dfdq,
                                     Triplets& dfdv) const {
  const size_t m = g_.index.size();
  for (size_t a = 0; a < m; ++a)
    for (size_t b = 0; b < m; ++b) {
      const double gg = g_.weight[a] * g_.weight[b];
      if (k_t != 0.0) dfdq.emplace_back(g_.index[a], g_.index[b], -k_t * gg);
      if (c_t != 0.0) dfdv.emplace_back(g_.index[a], g_.index[b], -c_t * gg);
    }
}

// ---------------------------------------------------------------- bilinear elastic

BilinearSpringTerm::BilinearSpringTerm(std::string name, DeformationMap g,
                                       const SpringParameters& p)
    : DeformationSpring(std::move(name), std::move(g), p.damping_N_s_per_m),
      k1_(p.stiffness_N_per_m),
      fy_(p.yield_force_N),
      k2_(p.post_yield_stiffness_N_per_m),
      dy_(p.yield_force_N / p.stiffness_N_per_m) {
  CheckParameters(name_, p, false);
}

double BilinearSpringTerm::SpringForce(double d) const {
  if (std::fabs(d) <= dy_) return k1_ * d;
  return Sign(d) * (fy_ + k2_ * (std::fabs(d) - dy_));
}

double BilinearSpringTerm::SpringTangent(double d) const {
  return std::fabs(d) <= dy_ ? k1_ : k2_;
}

void BilinearSpringTerm::AddForce(double, const Vector& q, const Vector& v, Vector& f) const {
  ApplyForce(SpringForce(g_.Dot(q)) + c_ * g_.Dot(v), f);
}

void BilinearSpringTerm::AddJacobian(double, const Vector& q, const Vector&, Triplets& dfdq,
                                     Triplets& dfdv) const {
  ApplyTangent(SpringTangent(g_.Dot(q)), c_, dfdq, dfdv);
}

void BilinearSpringTerm::Switches(double, const Vector& q, const Vector&, double* s) const {
  s[0] = dy_ - std::fabs(g_.Dot(q));
}

double BilinearSpringTerm::AddForce1(double, double q, double v, const double*, double f) const {
  return ApplyForce1(SpringForce(Dot1(q)) + c_ * Dot1(v), f);
}

void BilinearSpringTerm::Switches1(double, double q, double, const double*, double* s) const {
  s[0] = dy_ - std::fabs(Dot1(q));
}

// ---------------------------------------------------------------- gap

GapSpringTerm::GapSpringTerm(std::string name, DeformationMap g, double stiffness_N_per_m,
                             double gap_m, int direction, double damping_N_s_per_m)
    : DeformationSpring(std::move(name), std::move(g), damping_N_s_per_m),
      k1_(stiffness_N_per_m),
      gap_(gap_m),
      dir_(direction) {
  if (!(k1_ > 0.0) || !std::isfinite(k1_)) Refuse(name_, "stiffness_N_per_m", k1_, "k1 > 0");
  if (!(gap_ >= 0.0) || !std::isfinite(gap_)) Refuse(name_, "gap_m", gap_, "gap >= 0");
  if (dir_ != 1 && dir_ != -1)
    Refuse(name_, "gap_direction", dir_, "+1 (closes as d grows) or -1 (as d falls)");
}

double GapSpringTerm::SpringForce(double d, double d_dot) const {
  const double p = dir_ * d - gap_;
  if (!(p > 0.0)) return 0.0;
  return dir_ * (k1_ * p + c_ * dir_ * d_dot);
}

void GapSpringTerm::AddForce(double, const Vector& q, const Vector& v, Vector& f) const {
  const double d = g_.Dot(q);
  if (dir_ * d - gap_ > 0.0) ApplyForce(SpringForce(d, g_.Dot(v)), f);
}

void GapSpringTerm::AddJacobian(double, const Vector& q, const Vector&, Triplets& dfdq,
                                Triplets& dfdv) const {
  // dF/dd = dir k1 dir = k1, dF/dd' = dir c dir = c while closed
  if (dir_ * g_.Dot(q) - gap_ > 0.0) ApplyTangent(k1_, c_, dfdq, dfdv);
}

void GapSpringTerm::Switches(double, const Vector& q, const Vector&, double* s) const {
  s[0] = dir_ * g_.Dot(q) - gap_;
}

double GapSpringTerm::AddForce1(double, double q, double v, const double*, double f) const {
  const double d = Dot1(q);
  if (dir_ * d - gap_ > 0.0) f = ApplyForce1(SpringForce(d, Dot1(v)), f);
  return f;
}

void GapSpringTerm::Switches1(double, double q, double, const double*, double* s) const {
  s[0] = dir_ * Dot1(q) - gap_;
}

// ---------------------------------------------------------------- hysteretic

HystereticSpringTerm::HystereticSpringTerm(std::string name, DeformationMap g,
                                           const SpringParameters& p)
    : DeformationSpring(std::move(name), std::move(g), p.damping_N_s_per_m),
      k1_(p.stiffness_N_per_m),
      fy_(p.yield_force_N),
      k2_(p.post_yield_stiffness_N_per_m) {
  CheckParameters(name_, p, true);
  h_ = k1_ * k2_ / (k1_ - k2_);
}

HystereticSpringTerm::Response HystereticSpringTerm::Evaluate(double d, double plastic_m) const {
  const double xi = k1_ * (d - plastic_m) - h_ * plastic_m;  // trial force less back force
  if (std::fabs(xi) <= fy_) return {k1_ * (d - plastic_m), k1_, plastic_m, 0};
  const int s = Sign(xi);
  const double dgamma = (std::fabs(xi) - fy_) / (k1_ + h_);
  const double dp = plastic_m + s * dgamma;
  return {k1_ * (d - dp), k2_, dp, s};
}

void HystereticSpringTerm::InitHistory(double* history) const {
  history[kPlastic] = 0.0;
  history[kFlow] = 0.0;
}

void HystereticSpringTerm::AddForceWithHistory(double, const Vector& q, const Vector& v,
                                               const double* history, Vector& f) const {
  ApplyForce(Evaluate(g_.Dot(q), history[kPlastic]).force_N + c_ * g_.Dot(v), f);
}

void HystereticSpringTerm::AddJacobianWithHistory(double, const Vector& q, const Vector&,
                                                  const double* history, Triplets& dfdq,
                                                  Triplets& dfdv) const {
  ApplyTangent(Evaluate(g_.Dot(q), history[kPlastic]).tangent, c_, dfdq, dfdv);
}

void HystereticSpringTerm::SwitchesWithHistory(double, const Vector& q, const Vector& v,
                                               const double* history, double* s) const {
  const double dp = history[kPlastic];
  const double xi = k1_ * (g_.Dot(q) - dp) - h_ * dp;
  const double flow = history[kFlow];
  s[0] = flow > 0.0 ? -g_.Dot(v) : fy_ - xi;
  s[1] = flow < 0.0 ? g_.Dot(v) : fy_ + xi;
}

void HystereticSpringTerm::CommitHistory(double, const Vector& q, const Vector&,
                                         double* history) const {
  const Response r = Evaluate(g_.Dot(q), history[kPlastic]);
  history[kPlastic] = r.plastic;
  history[kFlow] = r.flow;
}

void HystereticSpringTerm::AddForce(double t, const Vector& q, const Vector& v, Vector& f) const {
  double h[2];
  InitHistory(h);
  AddForceWithHistory(t, q, v, h, f);
}

void HystereticSpringTerm::AddJacobian(double t, const Vector& q, const Vector& v, Triplets& dfdq,
                                       Triplets& dfdv) const {
  double h[2];
  InitHistory(h);
  AddJacobianWithHistory(t, q, v, h, dfdq, dfdv);
}

void HystereticSpringTerm::Switches(double t, const Vector& q, const Vector& v, double* s) const {
  double h[2];
  InitHistory(h);
  SwitchesWithHistory(t, q, v, h, s);
}

}  // namespace rq
