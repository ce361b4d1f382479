// verification/sdof_reference.cpp: piecewise closed-form solution of the seed §6.1 problem.
#include "verification/sdof_reference.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "core/verify.h"

namespace rq {

namespace {

void RequireFinite(const char* name, double value, bool non_negative) {
  if (std::isfinite(value) && (!non_negative || value >= 0.0)) return;
  std::ostringstream os;
  os.precision(17);
  os << name << ": expected a finite value" << (non_negative ? " >= 0" : "") << ", got "
     << value;
  throw InputError(os.str());
}

// root of a function that is monotone on [lo, hi], inside(value) true just above lo
// (lo itself is never evaluated: it may be the start of a phase, where the value is
// exactly 0) and false at hi. f(tau) returns {value, derivative}. safeguarded Newton:
// a Newton step that leaves the bracket is replaced by bisection; the bracket shrinks
// at every evaluation. stops when the Newton step no longer moves the iterate or the
// bracket holds no long double in between.
template <class F, class Inside>
long double RefineRoot(F f, Inside inside, long double lo, long double hi) {
  long double t = 0.5L * (lo + hi);
  for (int it = 0; it < 400; ++it) {
    const auto [value, slope] = f(t);
    if (value == 0.0L) return t;
    if (inside(value)) {
      lo = t;
    } else {
      hi = t;
    }
    if (std::nextafter(lo, hi) >= hi) return t;
    long double next = t - value / slope;
    if (!(next > lo && next < hi)) next = 0.5L * (lo + hi);  // also catches slope = 0
    if (next == t) return t;
    t = next;
  }
  RQ_VERIFY(false, "sdof reference: root refinement did not converge in [" << (double)lo
                                                                           << ", "
                                                                           << (double)hi
                                                                           << "] s");
  return t;
}

}  // namespace

SdofProblem SeedSdofProblem(bool contact) {
  SdofProblem p;
  p.omega_rad_s = 2.0 * std::numbers::pi / 10.0;
  p.damping_ratio = 0.1;
  p.gravity_N = 9.8;
  p.contact = contact;
  p.stiffness_N_per_m = 5e3;
  p.gap_m = 0.03;
  return p;
}

SdofReference::Model SdofReference::MakeModel(long double k, long double c, long double f) {
  Model m{};
  m.k = k;
  m.c = c;
  m.f = f;
  m.half_c = 0.5L * c;
  if (k == 0.0L) {
    // k = w^2 (+ K) = 0 means w = 0, so c = 2 zeta w = 0 too.
    RQ_VERIFY(c == 0.0L, "sdof reference: zero stiffness with damping " << (double)c);
    m.kind = Model::Kind::kNoStiffness;
    return m;
  }
  m.x_static = f / k;
  const long double lambda = k - m.half_c * m.half_c;
  if (lambda > 0.0L) {
    m.kind = Model::Kind::kUnderdamped;
    m.root = std::sqrt(lambda);
    m.scan_step_s = 2.0L * std::numbers::pi_v<long double> / m.root / 16.0L;
  } else if (lambda == 0.0L) {
    m.kind = Model::Kind::kCritical;
  } else {
    m.kind = Model::Kind::kOverdamped;
    m.root = std::sqrt(-lambda);
  }
  return m;
}

SdofReference::SdofReference(const SdofProblem& problem, double t_end_s)
    : problem_(problem), t_end_s_(t_end_s) {
  RequireFinite("SdofProblem.omega_rad_s", problem.omega_rad_s, true);
  RequireFinite("SdofProblem.damping_ratio", problem.damping_ratio, true);
  RequireFinite("SdofProblem.gravity_N", problem.gravity_N, false);
  RequireFinite("SdofProblem.stiffness_N_per_m", problem.stiffness_N_per_m, true);
  RequireFinite("SdofProblem.gap_m", problem.gap_m, false);
  RequireFinite("SdofProblem.x0_m", problem.x0_m, false);
  RequireFinite("SdofProblem.v0_m_s", problem.v0_m_s, false);
  if (!(std::isfinite(t_end_s) && t_end_s > 0.0)) {
    std::ostringstream os;
    os.precision(17);
    os << "SdofReference t_end_s: expected a finite value > 0, got " << t_end_s;
    throw InputError(os.str());
  }
  t_limit_s_ = (long double)t_end_s + 1e-9L * std::max<long double>(t_end_s, 1.0L);
  gap_ = problem.gap_m;

  const long double w = problem.omega_rad_s;
  const long double c = 2.0L * (long double)problem.damping_ratio * w;
  const long double g = problem.gravity_N;
  const long double kc = problem.stiffness_N_per_m;
  free_ = MakeModel(w * w, c, g);
  contact_ = MakeModel(w * w + kc, c, g + kc * gap_);

  // the initial phase: inside the gap spring if x0 > G, or at x0 = G moving (or, at
  // rest, accelerated) into it.
  const long double x0 = problem.x0_m, v0 = problem.v0_m_s;
  bool contact = false;
  if (problem.contact) {
    contact = x0 > gap_ || (x0 == gap_ && (v0 > 0.0L || (v0 == 0.0L && g - w * w * x0 > 0.0L)));
  }

  Segment seg = MakeSegment(0.0L, x0, v0, contact);
  for (;;) {
    segments_.push_back(seg);
    starts_s_.push_back(seg.t0);
    phases_report_.push_back(Phase{(double)seg.t0, seg.contact,
                                   (double)(model(seg).x_static + seg.y0), (double)seg.v0});
    if (!problem.contact) break;
    const long double tau = PhaseDuration(seg, t_limit_s_ - seg.t0);
    if (tau < 0.0L) break;
    if (segments_.size() >= kMaxPhases) {
      std::ostringstream os;
      os << "SdofReference: more than " << kMaxPhases << " contact phases before t = "
         << (double)(seg.t0 + tau) << " s (t_end_s = " << t_end_s << " s); shorten t_end_s";
      throw InputError(os.str());
    }
    const LdState at_switch = Evaluate(seg, tau);
    const long double t_switch = seg.t0 + tau;
    switch_times_s_.push_back((double)t_switch);
    seg = MakeSegment(t_switch, gap_, at_switch.v, !seg.contact);
  }
}

SdofReference::Segment SdofReference::MakeSegment(long double t0, long double x0,
                                                  long double v0, bool contact) const {
  Segment s{};
  s.t0 = t0;
  s.contact = contact;
  const Model& m = contact ? contact_ : free_;
  s.y0 = x0 - m.x_static;
  s.v0 = v0;
  s.a0 = m.f - m.c * v0 - m.k * x0;
  s.j0 = -m.c * s.a0 - m.k * v0;
  return s;
}

SdofReference::LdState SdofReference::Evaluate(const Segment& s, long double tau) const {
  const Model& m = model(s);
  if (m.kind == Model::Kind::kNoStiffness) {
    // x'' = f (c = 0, k = 0).
    return LdState{s.y0 + tau * (s.v0 + 0.5L * s.a0 * tau), s.v0 + s.a0 * tau, s.a0};
  }
  // e1 = e^{-a tau} C(tau), e2 = e^{-a tau} S(tau).
  long double e1 = 0.0L, e2 = 0.0L;
  const long double a = m.half_c;
  switch (m.kind) {
    case Model::Kind::kUnderdamped: {
      const long double e = std::exp(-a * tau);
      e1 = e * std::cos(m.root * tau);
      e2 = e * std::sin(m.root * tau) / m.root;
      break;
    }
    case Model::Kind::kCritical: {
      const long double e = std::exp(-a * tau);
      e1 = e;
      e2 = tau * e;
      break;
    }
    case Model::Kind::kOverdamped: {
      const long double st = m.root * tau;
      if (st < 1.0L) {
        const long double e = std::exp(-a * tau);
        e1 = e * std::cosh(st);
        e2 = e * std::sinh(st) / m.root;
      } else {
        // cosh and sinh alone would overflow for long phases; s < a, so both decay.
        // s - a = -k / (s + a) without the cancellation of s - a for heavy damping.
        const long double ep = std::exp(-m.k / (m.root + a) * tau);
        const long double em = std::exp(-(m.root + a) * tau);
        e1 = 0.5L * (ep + em);
        e2 = 0.5L * (ep - em) / m.root;
      }
      break;
    }
    case Model::Kind::kNoStiffness:
      break;
  }
  auto homogeneous = [&](long double p0, long double p1) {
    return p0 * e1 + (p1 + a * p0) * e2;
  };
  return LdState{m.x_static + homogeneous(s.y0, s.v0), homogeneous(s.v0, s.a0),
                 homogeneous(s.a0, s.j0)};
}

long double SdofReference::PhaseDuration(const Segment& s, long double tau_max) const {
  if (!(tau_max > 0.0L)) return -1.0L;
  const Model& m = model(s);
  // the phase lasts while x - G keeps the sign of its kind: > 0 in contact, <= 0 free.
  const bool contact = s.contact;
  auto inside = [contact](long double d) { return contact ? d > 0.0L : d <= 0.0L; };
  auto gap_and_slope = [&](long double tau) {
    const LdState st = Evaluate(s, tau);
    return std::pair<long double, long double>{st.x - gap_, st.v};
  };
  auto velocity_and_slope = [&](long double tau) {
    const LdState st = Evaluate(s, tau);
    return std::pair<long double, long double>{st.v, st.a};
  };
  // x' of an underdamped phase vanishes every half damped period, so a step of 1/16
  // period holds at most one zero of x'; x' of the other kinds vanishes at most once.
  const long double step = m.scan_step_s > 0.0L ? m.scan_step_s : tau_max / 16.0L;
  long double p = 0.0L, vp = s.v0;
  while (p < tau_max) {
    const long double q = std::min(p + step, tau_max);
    const LdState sq = Evaluate(s, q);
    const long double dq = sq.x - gap_;
    if ((vp < 0.0L && sq.v > 0.0L) || (vp > 0.0L && sq.v < 0.0L)) {
      // x - G is monotone on either side of the extremum at te.
      const bool rising = vp > 0.0L;
      const long double te = RefineRoot(
          velocity_and_slope, [rising](long double v) { return rising ? v > 0.0L : v < 0.0L; },
          p, q);
      const long double de = Evaluate(s, te).x - gap_;
      if (!inside(de)) return RefineRoot(gap_and_slope, inside, p, te);
      if (!inside(dq)) return RefineRoot(gap_and_slope, inside, te, q);
    } else if (!inside(dq)) {
      return RefineRoot(gap_and_slope, inside, p, q);
    }
    p = q;
    vp = sq.v;
  }
  return -1.0L;
}

const SdofReference::Segment& SdofReference::Find(double t_s) const {
  if (!(std::isfinite(t_s) && t_s >= 0.0 && (long double)t_s <= t_limit_s_)) {
    std::ostringstream os;
    os.precision(17);
    os << "SdofReference: t = " << t_s << " s outside the solved interval [0, " << t_end_s_
       << "] s";
    throw InputError(os.str());
  }
  const auto it = std::upper_bound(starts_s_.begin(), starts_s_.end(), (long double)t_s);
  return segments_[static_cast<std::size_t>(it - starts_s_.begin()) - 1];
}

SdofReference::State SdofReference::state(double t_s) const {
  const Segment& s = Find(t_s);
  const LdState st = Evaluate(s, (long double)t_s - s.t0);
  return State{(double)st.x, (double)st.v, (double)st.a};
}

double SdofReference::x(double t_s) const {
  const Segment& s = Find(t_s);
  return (double)Evaluate(s, (long double)t_s - s.t0).x;
}

double SdofReference::v(double t_s) const {
  const Segment& s = Find(t_s);
  return (double)Evaluate(s, (long double)t_s - s.t0).v;
}

double SdofReference::a(double t_s) const {
  const Segment& s = Find(t_s);
  return (double)Evaluate(s, (long double)t_s - s.t0).a;
}

bool SdofReference::in_contact(double t_s) const { return Find(t_s).contact; }

}  // namespace rq
