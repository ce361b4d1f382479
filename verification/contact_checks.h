// verification/contact_checks.h: wheel-rail contact (core/contact/hertz.h, kalker.h,
// creep.h, fastsim.h) against independent answers; each tolerance is derived next to its
// check in contact_checks.cpp. all of them together run in well under a second.
#pragma once

#include "verification/check.h"

namespace rq::verification {

// the Hertz potential integrals by the trapezoid rule, with no elliptic integral (an
// independent answer for core/contact/hertz.h; the derivation is in tests/test_hertz.cpp):
// the approach delta (m) and the relative curvatures A, B (1/m) that the ellipsoidal
// pressure p0 (Pa) over the semi-axes a, b (m) implies, for the combined modulus E* (Pa).
struct HertzQuadrature {
  double delta = 0.0, A = 0.0, B = 0.0;
};
HertzQuadrature HertzIntegrals(double a, double b, double p0, double e_star);

// Hertz: the sphere closed form; the wheel r = 0.46 m on a 0.3 m rail crown at 100 kN
// against an independent trapezoid quadrature of the Hertz potential integrals (A, B
// and the approach given back); N(delta(N)) = N; the line-contact limit; the table fast
// path against the exact solve.
Checks HertzChecks();

// creep: Kalker's table at its nodes and between them; Shen-Hedrick-Elkins limits; FASTSIM
// against the linear simplified theory, full slip, spin sign; the FASTSIM vs
// Shen-Hedrick-Elkins discrepancy at moderate creepage (reported, not asserted: an
// at_least check with limit 0).
Checks CreepChecks();

// both of the above, in that order.
Checks ContactChecks();

}  // namespace rq::verification
