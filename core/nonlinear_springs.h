// core/nonlinear_springs.h: nonlinear springs as force terms on a deformation
//
//   d = g . q,   d' = g . q',   f += -g F(d, d', history)                       (1)
//
// with a sparse vector g (n): on a full structure g is the row of the constraint map T
// for (node_j, dof) minus the row for (node_i, dof) (core/structure/spring_terms.h); on a
// modal system g_modal = phi^T g, so one term serves both. F is the spring's tension
// (positive when d > 0 pushes back), so f = -g F is the force on the dofs (the sign
// convention of core/second_order_system.h). a dashpot c adds c d' to F. the Jacobians
// are exact: df/dq = -(dF/dd) g g^T, df/dv = -(dF/dd') g g^T.
//
// laws (k1 = stiffness, F_y = yield force, k2 = post-yield stiffness, d_y = F_y / k1):
//   bilinear elastic   F = k1 d for |d| <= d_y, else sign(d) (F_y + k2 (|d| - d_y));
//                      no history. switch s = d_y - |d| (the two kinks).
//   gap (contact)      p = dir d - gap (dir = +1 or -1), F = dir (k1 p + c p') while
//                      p > 0, else 0 (the dashpot acts only while closed, and may pull
//                      while a closed gap opens fast: Kelvin-Voigt). switch s = p, so
//                      the exact integrator puts contact onset on a step boundary.
//   hysteretic         bilinear with linear kinematic hardening: 1D rate-independent
//                      plasticity, Simo & Hughes, "Computational Inelasticity" (1998)
//                      §1.3 (Box 1.5 for kinematic hardening alone): elastic modulus
//                      k1, hardening modulus H = k1 k2 / (k1 - k2) so that the tangent
//                      after yield is k1 H / (k1 + H) = k2; return mapping from the
//                      committed plastic deformation d_p (back force H d_p):
//                        xi = k1 (d - d_p) - H d_p,   elastic while |xi| <= F_y, else
//                        dgamma = (|xi| - F_y) / (k1 + H),
//                        F = k1 (d - d_p - sign(xi) dgamma),  d_p <- d_p + sign(xi) dgamma
//                      history (2): d_p and the flow direction of the last accepted step
//                      (+1, -1, or 0 when it ended elastic).
//
// hysteretic switches (2), positive while the upper (lower) yield surface is inactive:
//   committed state elastic:           s_up = F_y - xi(d),   s_lo = F_y + xi(d)
//   committed state flowing upward:    s_up = -d'   (a reversal ends the flow)
//   committed state flowing downward:  s_lo = +d'
// with fixed history F(d) is smooth except where xi = +-F_y, which the elastic form
// marks; after a flowing step d sits on that kink, and the path leaves it only by a
// reversal (d' = 0), which the velocity form marks so that an integrator that locates
// events commits the plastic deformation at the turning point. across a commit each
// switch keeps its sign (elastic -> flowing: s_up < 0 before and -d' < 0 after), so a
// commit never makes a spurious event.
#pragma once

#include <string>
#include <vector>

#include "core/second_order_system.h"

namespace rq {

// a sparse vector g (n): d = g . q.
struct DeformationMap {
  std::vector<int> index;      // dofs with a nonzero weight
  std::vector<double> weight;  // the same length as index
  int size = 0;                // n, the length of q

  double Dot(const Vector& x) const;
};

// what a bilinear or hysteretic spring needs; throws InputError naming `name` and the
// value for k1 <= 0, F_y <= 0, c < 0, k2 < 0, or (hysteretic) k2 >= k1.
struct SpringParameters {
  double stiffness_N_per_m = 0.0;             // k1
  double yield_force_N = 0.0;                 // F_y
  double post_yield_stiffness_N_per_m = 0.0;  // k2
  double damping_N_s_per_m = 0.0;             // c
};

// the common part: the map g, the name, the dashpot, and (1).
class DeformationSpring : public ForceTerm {
 public:
  DeformationSpring(std::string name, DeformationMap g, double damping_N_s_per_m);
  std::string Name() const override { return name_; }
  bool HasJacobian() const override { return true; }
  const DeformationMap& map() const { return g_; }
  double damping() const { return c_; }

 protected:
  // f (n) += -g F.
  void ApplyForce(double force_N, Vector& f) const;
  // dfdq += -k_t g g^T, dfdv += -c_t g g^T (n x n).
  void ApplyTangent(double k_t, double c_t, Triplets& dfdq, Triplets& dfdv) const;
  // the one-dof form (g.size == 1, every index 0): Dot and ApplyForce on scalars, the same
  // operations in the same order.
  bool OneDof() const { return g_.size == 1; }
  double Dot1(double x) const {
    double d = 0.0;
    for (double w : g_.weight) d += w * x;
    return d;
  }
  double ApplyForce1(double force_N, double f) const {
    for (double w : g_.weight) f -= w * force_N;
    return f;
  }

  std::string name_;
  DeformationMap g_;
  double c_;
};

class BilinearSpringTerm final : public DeformationSpring {
 public:
  BilinearSpringTerm(std::string name, DeformationMap g, const SpringParameters& p);
  // F (N) and dF/dd (N/m) at deformation d, without the dashpot.
  double SpringForce(double d) const;
  double SpringTangent(double d) const;

  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override;
  void AddJacobian(double t, const Vector& q, const Vector& v, Triplets& dfdq,
                   Triplets& dfdv) const override;
  int NumSwitches() const override { return 1; }
  void Switches(double t, const Vector& q, const Vector& v, double* s) const override;
  bool HasScalarForm() const override { return OneDof(); }
  double AddForce1(double t, double q, double v, const double* history, double f) const override;
  void Switches1(double t, double q, double v, const double* history, double* s) const override;

 private:
  double k1_, fy_, k2_, dy_;
};

class GapSpringTerm final : public DeformationSpring {
 public:
  // throws InputError naming `name` for k1 <= 0, gap < 0, direction not +-1, c < 0.
  GapSpringTerm(std::string name, DeformationMap g, double stiffness_N_per_m, double gap_m,
                int direction, double damping_N_s_per_m);
  // F (N) at (d, d'), dashpot included (0 while open).
  double SpringForce(double d, double d_dot) const;

  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override;
  void AddJacobian(double t, const Vector& q, const Vector& v, Triplets& dfdq,
                   Triplets& dfdv) const override;
  int NumSwitches() const override { return 1; }
  void Switches(double t, const Vector& q, const Vector& v, double* s) const override;
  bool HasScalarForm() const override { return OneDof(); }
  double AddForce1(double t, double q, double v, const double* history, double f) const override;
  void Switches1(double t, double q, double v, const double* history, double* s) const override;

 private:
  double k1_, gap_;
  int dir_;
};

class HystereticSpringTerm final : public DeformationSpring {
 public:
  static constexpr int kPlastic = 0;  // history[kPlastic]: d_p, m
  static constexpr int kFlow = 1;     // history[kFlow]: +1, -1 or 0
  HystereticSpringTerm(std::string name, DeformationMap g, const SpringParameters& p);

  // the return mapping from committed d_p at deformation d (no dashpot).
  struct Response {
    double force_N;   // F
    double tangent;   // dF/dd, N/m: k1 elastic, k2 while flowing
    double plastic;   // d_p after the mapping
    int flow;         // sign(xi) while flowing, else 0
  };
  Response Evaluate(double d, double plastic_m) const;
  double hardening_modulus() const { return h_; }

  // the history-less calls use the virgin history (d_p = 0, elastic).
  void AddForce(double t, const Vector& q, const Vector& v, Vector& f) const override;
  void AddJacobian(double t, const Vector& q, const Vector& v, Triplets& dfdq,
                   Triplets& dfdv) const override;
  int NumSwitches() const override { return 2; }
  void Switches(double t, const Vector& q, const Vector& v, double* s) const override;

  int HistorySize() const override { return 2; }
  void InitHistory(double* history) const override;
  void AddForceWithHistory(double t, const Vector& q, const Vector& v, const double* history,
                           Vector& f) const override;
  void AddJacobianWithHistory(double t, const Vector& q, const Vector& v,
                              const double* history, Triplets& dfdq,
                              Triplets& dfdv) const override;
  void SwitchesWithHistory(double t, const Vector& q, const Vector& v, const double* history,
                           double* s) const override;
  void CommitHistory(double t, const Vector& q, const Vector& v,
                     double* history) const override;

 private:
  double k1_, fy_, k2_, h_;
};

}  // namespace rq
