// solvers/modal_transfer.h: the exact one-step transfer of a single modal equation
//
//   z'' + c z' + k z = p(tau),   p(tau) = sum_{j=0..3} a_j (tau/h)^j,  0 <= tau <= h   (1)
//
// (seed eq. 11-12 with c = C~_ii, k = omega_i^2; the right-hand side approximated by a
// polynomial as in seed §5.2). the solution at tau = h is written as increments so that
// the small change of a step is never the difference of two large numbers:
//
//   z(h) - z(0) = ezz z0 + ezv v0 + sum_j gz[j] a_j
//   v(h) - v(0) = evz z0 + evv v0 + sum_j gv[j] a_j                                   (2)
//
// with g the impulse response (g'' + c g' + k g = 0, g(0) = 0, g'(0) = 1) and
// phi = g' + c g the free response from a unit displacement:
//   ezz = phi(h) - 1, ezv = g(h), evz = phi'(h), evv = g'(h) - 1,
//   gz[j] = int_0^h g(h-s) (s/h)^j ds,  gv[j] = int_0^h g'(h-s) (s/h)^j ds.
//
// one method for every mode type (underdamped, critical, overdamped, undamped, k = 0
// rigid-body, c = k = 0): the Taylor series of g and phi follow from the recurrence
// d_{n+2} = -c d_{n+1} - k d_n and integrate term by term, so every coefficient is a
// sum of terms that shrink like rho^n / n! with rho = h (|c| + sqrt k). it is summed
// in long double for rho <= 1/2, with no cancellation at small omega h (the textbook
// closed forms, e.g. Nigam & Jennings 1969, lose (omega h)^-(j+2) to cancellation).
// for rho > 1/2 the step is halved s times and the transfer composed back ("scaling
// and squaring" of the step, as for the matrix exponential, Moler & Van Loan 2003):
//   E_2h = 2 E + E E,   G_2h[j] = 2^-j ((I + E) G[j] + sum_{i<=j} C(j,i) G[i]),
// where the second half's polynomial is re-expanded about its start.
#pragma once

namespace rq {

struct ModalTransfer {
  static constexpr int kMaxDegree = 3;
  double ezz = 0, ezv = 0, evz = 0, evv = 0;
  double gz[kMaxDegree + 1] = {0, 0, 0, 0};
  double gv[kMaxDegree + 1] = {0, 0, 0, 0};
};

// transfer of eq. (1) over a step h > 0, for any finite c and k >= 0.
ModalTransfer ComputeModalTransfer(double c, double k, double h);

}  // namespace rq
