// the wheel model's mechanics on geometries with closed-form answers: polygon overlap
// areas, Hertz penetration under a known load, the guard force from the embedded area,
// the derailment criterion and its irreversibility.
#include <gtest/gtest.h>

#include <cmath>

#include "core/contact/contact_geometry.h"
#include "core/contact/section_overlap.h"
#include "core/contact/track_contact.h"
#include "core/contact/wheel_events.h"
#include "core/contact/wheel_rail.h"
#include "core/contact/wheel_rail_builder.h"
#include "core/coupled/wheel_statistics.h"

namespace rq::contact {
namespace {

TEST(SectionOverlap, RectanglesAndTriangle) {
  Polygon a, b;
  // two rectangles: overlap 0.03 x 0.02
  const Overlap o = ConvexClipOverlap(Rectangle(0.0, 0.1, 0.0, 0.05), Rectangle(0.07, 0.2, 0.03, 0.3), a, b);
  EXPECT_NEAR(o.area_m2, 0.03 * 0.02, 1e-15);
  EXPECT_NEAR(o.centroid.x(), 0.085, 1e-12);
  EXPECT_NEAR(o.centroid.y(), 0.04, 1e-12);
  // a clockwise non-convex L against a square: the L's arm inside the square only
  const Polygon l = {Point2(0, 0), Point2(0, 2), Point2(1, 2), Point2(1, 1), Point2(2, 1), Point2(2, 0)};
  const Overlap ol = ConvexClipOverlap(l, Rectangle(0.5, 1.5, 0.5, 1.5), a, b);
  EXPECT_NEAR(ol.area_m2, 0.75, 1e-14);  // the square minus the L's missing quarter
  // disjoint
  EXPECT_EQ(ConvexClipOverlap(Rectangle(0, 1, 0, 1), Rectangle(2, 3, 0, 1), a, b).area_m2, 0.0);
  // a triangle cut by a half-plane strip: area of y <= 0.5 part of the unit right triangle
  const Polygon tri = {Point2(0, 0), Point2(1, 0), Point2(0, 1)};
  EXPECT_NEAR(ConvexClipOverlap(tri, Rectangle(-1, 2, -1, 0.5), a, b).area_m2, 0.5 - 0.125, 1e-15);
}

// a flat wheel on a flat rail: every dy has one tread candidate at zero gap.
WheelRail FlatWheel(double hertz_k, WheelRailParameters p) {
  CandidateTable t;
  t.dy0_m = -0.1;
  t.step_m = 0.01;
  for (int i = 0; i <= 20; ++i) {
    CandidatePoint c;
    c.present = true;
    c.radius_m = 0.43;
    c.hertz_k = hertz_k;
    t.nodes.push_back({c, CandidatePoint()});
  }
  // wheel: flat tread 0.13 m wide from the back face at -0.07 (no flange)
  std::vector<Point2> wheel = {Point2(-0.07, 0.0), Point2(0.06, 0.0)};
  wheel.insert(wheel.begin() + 1, Point2(0.0, 0.0));
  std::vector<Point2> rail = {Point2(-0.035, 0.0), Point2(0.035, 0.0)};
  return WheelRail(t, wheel, rail, 0.0, 0.0, 0.75, 0.43, p);
}

TEST(WheelRail, HertzApproachUnderAKnownLoad) {
  WheelRailParameters p;
  p.creep = CreepLaw::kNone;
  const double k = 1.0e11;
  const WheelRail w = FlatWheel(k, p);
  WheelInput in;
  in.dz = -1.0e-4;  // 0.1 mm into the rail
  WheelOutput o;
  w.Evaluate(in, WheelState::kOnRail, o);
  EXPECT_NEAR(o.vertical_N, k * std::pow(1e-4, 1.5), 1e-9 * k * std::pow(1e-4, 1.5));
  EXPECT_NEAR(o.q_z, o.vertical_N, 1e-9);
  // the vertical force at the tape line, b = 0.75 m from the centre: roll moment b N
  EXPECT_NEAR(o.q_roll, 0.75 * o.vertical_N, 1e-6);
  EXPECT_TRUE(o.on_rail_contact);
  in.dz = 1e-4;  // lifted: no force
  w.Evaluate(in, WheelState::kOnRail, o);
  EXPECT_EQ(o.q_z, 0.0);
  EXPECT_NEAR(o.clearance_m, 1e-4, 1e-15);
}

TEST(WheelRail, DerailmentIsForGood) {
  WheelRailParameters p;
  p.u_d1_m = 0.07;
  p.u_d2_m = 0.05;
  const WheelRail w = FlatWheel(1e11, p);
  WheelInput in;
  in.dy = 0.069;
  EXPECT_EQ(w.Next(in, WheelState::kOnRail), WheelState::kOnRail);
  in.dy = 0.0701;
  EXPECT_EQ(w.Next(in, WheelState::kOnRail), WheelState::kDerailedField);
  in.dy = 0.0;
  EXPECT_EQ(w.Next(in, WheelState::kDerailedField), WheelState::kDerailedField);
  in.dy = -0.0501;
  EXPECT_EQ(w.Next(in, WheelState::kOnRail), WheelState::kDerailedGauge);
}

TEST(WheelRail, GuardForceIsStiffnessTimesEmbeddedArea) {
  WheelRailParameters p;
  p.track_surface_z_m = -0.2;
  p.track_stiffness_N_per_m = 1e8;
  GuardGeometry g;
  g.field_side = true;
  g.y_near_m = 0.15;
  g.width_m = 0.05;
  g.height_m = 0.15;  // top at -0.05
  g.stiffness_N_per_m2 = 2e9;
  p.guards = {g};
  const WheelRail w = FlatWheel(1e11, p);
  // derailed, resting 5 mm into the track surface at dy = 0.11 (the wheel, 0.04 .. 0.17,
  // clear of the rail head, which ends at 0.035): its field-side edge is 20 mm into the
  // guard over the guard's full height
  WheelInput in;
  in.dy = 0.11;
  in.dz = -0.205;
  WheelOutput o;
  w.Evaluate(in, WheelState::kDerailedField, o);
  // wheel bottom at -0.205, 5 mm into the surface (the guard reaches below it); its field
  // side leans 5 deg outward, so at height z it is 20 mm + (z + 0.205) tan(5 deg) into the
  // guard, for z in [-0.205, -0.05]: area = 0.155 x 0.02 + tan(5 deg) 0.155^2 / 2
  const double tn = std::tan(5.0 * M_PI / 180.0);
  const double area = 0.155 * 0.02 + tn * 0.155 * 0.155 / 2;
  EXPECT_NEAR(o.guard_N, 2e9 * area, 1e-6 * 2e9 * area);
  // (its direction: the guard's boundary inside the wheel, face and top; the leaning
  // gauge side also touches the rail's field corner here, so q_y is not the guard's alone)
  EXPECT_LT(o.q_y, 0.0);  // pushed back toward the rail
  EXPECT_NEAR(o.surface_N, 1e8 * 0.005, 1e-3);
  EXPECT_TRUE(o.guard_contact);
  EXPECT_FALSE(o.beyond_guard);
  // wholly past the guard: deviated
  in.dy = 0.3;
  in.dz = -0.1;
  EXPECT_EQ(w.Next(in, WheelState::kDerailedField), WheelState::kDeviated);
}

TEST(SectionOverlap, BoundaryOfTheClipInsideTheSubject) {
  Polygon a, b;
  std::vector<int> ta, tb;
  // subject [0, 0.1] x [0, 0.05], clip [0.07, 0.2] x [0.03, 0.3]: the overlap
  // [0.07, 0.1] x [0.03, 0.05]; the clip's boundary inside the subject is its left edge
  // (0.02 long, normal -y) and its bottom edge (0.03 long, normal -z)
  const OverlapWithBoundary o = ConvexClipOverlapWithBoundary(
      Rectangle(0.0, 0.1, 0.0, 0.05), Rectangle(0.07, 0.2, 0.03, 0.3), a, b, ta, tb);
  EXPECT_NEAR(o.overlap.area_m2, 0.03 * 0.02, 1e-15);
  EXPECT_NEAR(o.boundary.x(), -0.02, 1e-14);
  EXPECT_NEAR(o.boundary.y(), -0.03, 1e-14);
  // a clockwise non-convex L against a square [0.5, 1.5]^2: the square's boundary inside
  // the L is its left and bottom edges whole (1 each, normals -y, -z) and half of its right
  // and top edges (0.5 each, normals +y, +z; the L's notch corner (1, 1) is inside it)
  const Polygon l = {Point2(0, 0), Point2(0, 2), Point2(1, 2), Point2(1, 1), Point2(2, 1), Point2(2, 0)};
  const OverlapWithBoundary ol =
      ConvexClipOverlapWithBoundary(l, Rectangle(0.5, 1.5, 0.5, 1.5), a, b, ta, tb);
  EXPECT_NEAR(ol.overlap.area_m2, 0.75, 1e-14);
  EXPECT_NEAR(ol.boundary.x(), -0.5, 1e-14);
  EXPECT_NEAR(ol.boundary.y(), -0.5, 1e-14);
  // a U whose two arms enter the clip (two pieces joined by Sutherland-Hodgman's bridge
  // along the clip's bottom edge): the bridge cancels; the clip's bottom edge lies inside
  // the arms over 2 x 0.1, normal -z
  const Polygon u = {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0.9, 1), Point2(0.9, 0.1),
                     Point2(0.1, 0.1), Point2(0.1, 1), Point2(0, 1)};
  const OverlapWithBoundary ou =
      ConvexClipOverlapWithBoundary(u, Rectangle(-1, 2, 0.5, 2), a, b, ta, tb);
  EXPECT_NEAR(ou.overlap.area_m2, 2 * 0.1 * 0.5, 1e-14);
  EXPECT_NEAR(ou.boundary.x(), 0.0, 1e-14);
  EXPECT_NEAR(ou.boundary.y(), -0.2, 1e-14);
}

// the flat wheel derailed, with a track: surface at -0.2, k_T = 1e8 N/m (no damping); the
// flat rail [-0.035, 0.035] x [-0.2, 0] is a 0.07 m wide block, k_R = k_T / 0.07
WheelRailParameters DerailedParameters() {
  WheelRailParameters p;
  p.creep = CreepLaw::kNone;
  p.track_surface_z_m = -0.2;
  p.track_stiffness_N_per_m = 1e8;
  p.friction = 0.3;
  p.track_friction = 0.4;
  return p;
}

TEST(WheelRail, DerailedWheelPressedIntoTheGaugeFace) {
  const WheelRailParameters p = DerailedParameters();
  const WheelRail w = FlatWheel(1e11, p);
  const double k_r = 1e8 / 0.07;
  // the wheel (y from -0.07 to 0.06 about its tape line; its sides lean 5 deg outward)
  // beside the rail on its gauge side, 1 mm above the surface, its field edge w = 5 mm
  // into the gauge face at its bottom: dy + 0.06 = -0.035 + 0.005
  WheelInput in;
  in.dy = -0.09;
  in.dz = -0.199;
  WheelOutput o;
  w.Evaluate(in, WheelState::kDerailedGauge, o);
  // by hand: at height z the edge is w + (z + 0.199) tan(5 deg) into the rail, up to the
  // rail's top z = 0: a trapezoid of area 0.199 w + tan(5 deg) 0.199^2 / 2; the rail's
  // boundary inside the wheel: the gauge face (0.199, normal -y) and the top's first
  // w + 0.199 tan(5 deg) (normal +z)
  const double tn = std::tan(5.0 * M_PI / 180.0);
  const double area = 0.199 * 0.005 + tn * 0.199 * 0.199 / 2;
  const double top = 0.005 + 0.199 * tn, len = std::hypot(0.199, top);
  const double f = k_r * area;
  EXPECT_NEAR(o.rail_N, f, 1e-9 * f);
  EXPECT_NEAR(o.q_y, -f * 0.199 / len, 1e-9 * f);
  EXPECT_NEAR(o.q_z, f * top / len, 1e-9 * f);
  EXPECT_EQ(o.surface_N, 0.0);
  EXPECT_FALSE(o.head_support);  // a push on the face, not support
  // (the old height field S(y) = max(surface, head) made this a 0.199 m vertical overlap:
  // k_T 0.199 = 19.9 MN upward; here 3.9 MN, mostly sideways: k_R x the embedded area)
}

TEST(WheelRail, DerailedWheelLandsOnTheHeadAsOnTheTrack) {
  const WheelRail w = FlatWheel(1e11, DerailedParameters());
  // centred over the head and 1 mm into it: the head's whole width carries it
  WheelInput in;
  in.dz = -0.001;
  WheelOutput o;
  w.Evaluate(in, WheelState::kDerailedField, o);
  EXPECT_NEAR(o.q_z, 1e8 * 0.001, 1e-6 * 1e5);  // the track law k_T delta
  EXPECT_NEAR(o.q_y, 0.0, 1e-6);
  EXPECT_TRUE(o.head_support);
  EXPECT_NEAR(o.clearance_m, -0.001, 1e-12);
}

TEST(WheelRail, GuardTopCarriesAWheel) {
  WheelRailParameters p = DerailedParameters();
  GuardGeometry g;
  g.y_near_m = 0.15;
  g.width_m = 0.05;
  g.height_m = 0.15;  // top at -0.05
  g.stiffness_N_per_m2 = 2e9;
  p.guards = {g};
  const WheelRail w = FlatWheel(1e11, p);
  // the wheel (0.13 .. 0.26) over the whole guard top, 1 mm into it
  WheelInput in;
  in.dy = 0.2;
  in.dz = -0.051;
  WheelOutput o;
  w.Evaluate(in, WheelState::kDerailedField, o);
  EXPECT_NEAR(o.guard_N, 2e9 * 0.05 * 0.001, 1e-6 * 1e5);
  EXPECT_NEAR(o.q_z, 2e9 * 0.05 * 0.001, 1e-6 * 1e5);
  EXPECT_NEAR(o.q_y, 0.0, 1e-6);
  // carried on the top: the guard's transverse force (the seed's Fig. 13 quantity) is nil
  EXPECT_NEAR(o.guard_lateral_N, 0.0, 1e-6);
}

TEST(WheelRail, TrackSurfaceFrictionOpposesTheSlip) {
  const WheelRailParameters p = DerailedParameters();
  const WheelRail w = FlatWheel(1e11, p);
  // far from the rail (0.23 .. 0.36), 2 mm into the surface, sliding toward the field at
  // 2 m/s (20 v_reg: tanh = 1 - 8e-18)
  WheelInput in;
  in.dy = 0.3;
  in.dz = -0.202;
  in.dy_dot = 2.0;
  WheelOutput o;
  w.Evaluate(in, WheelState::kDerailedField, o);
  const double n = 1e8 * 0.002;
  EXPECT_NEAR(o.q_z, n, 1e-9 * n);
  EXPECT_NEAR(o.q_y, -0.4 * n, 1e-9 * n);
  in.dy_dot = -2.0;
  w.Evaluate(in, WheelState::kDerailedField, o);
  EXPECT_NEAR(o.q_y, 0.4 * n, 1e-9 * n);
  // at rest: no friction (the regularised law is odd in the slip)
  in.dy_dot = 0.0;
  w.Evaluate(in, WheelState::kDerailedField, o);
  EXPECT_EQ(o.q_y, 0.0);
}

// the Shinkansen pair with the study's track and guard (data/studies/train_sine.json)
std::shared_ptr<const WheelRail> Shinkansen() {
  WheelRailSetup s;
  s.pair = ShinkansenPair();
  s.params.track_surface_z_m = -0.19;
  s.params.track_stiffness_N_per_m = 1e8;
  s.params.track_friction = 0.4;
  GuardGeometry g;
  g.y_near_m = 0.16;
  g.width_m = 0.05;
  g.height_m = 0.15;
  g.stiffness_N_per_m2 = 2e9;
  s.params.guards = {g};
  return BuildWheelRail(s);
}

TEST(WheelRail, DerailedForceIsContinuousInPosition) {
  const auto w = Shinkansen();
  // a force continuous in position changes between neighbours h apart by O(h); a jump
  // (the old height field's 0.13-0.16 m steps: 6-9 MN) does not shrink with h. sweep at
  // h = 0.1 mm from a wheel deep in the rail to one on it, then at the largest change
  // refine h by 100: the change must shrink with h (by ~100; asserted: by 20)
  const double h = 1e-4;
  WheelOutput o;
  double worst = 0.0, at_dy = 0.0, at_dz = 0.0;
  bool along_y = true;
  auto change = [&](double dy, double dz, double step, bool y) {
    WheelInput a;
    a.dy = dy;
    a.dz = dz;
    w->Evaluate(a, WheelState::kDerailedField, o);
    const double fy = o.q_y, fz = o.q_z;
    (y ? a.dy : a.dz) += step;
    w->Evaluate(a, WheelState::kDerailedField, o);
    return std::hypot(o.q_y - fy, o.q_z - fz);
  };
  for (double dz : {-0.17, -0.1, -0.03, -0.005, 0.002})
    for (int i = 0; i < 4000; ++i) {
      const double c = change(-0.15 + i * h, dz, h, true);
      if (c > worst) { worst = c; at_dy = -0.15 + i * h; at_dz = dz; along_y = true; }
    }
  for (double dy : {-0.09, -0.05, 0.0, 0.05, 0.075, 0.12, 0.16})
    for (int i = 0; i < 2100; ++i) {
      const double c = change(dy, 0.01 - i * h, -h, false);
      if (c > worst) { worst = c; at_dy = dy; at_dz = 0.01 - i * h; along_y = false; }
    }
  double fine = 0.0;
  for (int i = 0; i < 100; ++i)
    fine = std::max(fine, along_y ? change(at_dy + i * h / 100, at_dz, h / 100, true)
                                  : change(at_dy, at_dz - i * h / 100, -h / 100, false));
  std::printf("largest force change over 0.1 mm: %.4g N at dy %.4f dz %.4f; "
              "over 1 um there: %.4g N\n", worst, at_dy, at_dz, fine);
  EXPECT_LT(fine, worst / 20.0);
}

TEST(WheelRail, GaugeSideLimitFromTheGeometry) {
  const WheelRailPair pair = ShinkansenPair();
  const ContactGeometryTable t(pair);
  // by hand, from the track's coordinates: the wheel's field-side end sits b + y_max from
  // the wheelset centre (b = S_fb / 2 + t_tape), the gauge face (gauge point) G / 2 from
  // the track centre: the end passes the face when the wheelset moved u = b + y_max - G / 2
  const double u = 0.5 * pair.track.flange_back_spacing_m + pair.track.tape_line_from_back_m +
                   pair.wheel.YMax() - 0.5 * pair.track.gauge_m;
  std::printf("Shinkansen: u_d2 = %.2f mm (wheel field end %.2f mm from the tape line)\n",
              t.U_d2() * 1e3, pair.wheel.YMax() * 1e3);
  EXPECT_NEAR(t.U_d2(), u, 1e-12);
  EXPECT_GT(t.U_d2(), 0.070);  // beyond u_d1: field-side derailment can come first
}

TEST(WheelRail, RigidWheelsetPushedToTheFieldSideDerailsFieldSideFirst) {
  const auto w = Shinkansen();
  // left wheel d_y = +u (toward its field side), right wheel d_y = -u (toward its gauge
  // side): the first flag must be the left's field-side derailment
  WheelInput left, right;
  for (double u = 0.0; u < 0.2; u += 1e-5) {
    left.dy = u;
    right.dy = -u;
    const WheelState l = w->Next(left, WheelState::kOnRail);
    const WheelState r = w->Next(right, WheelState::kOnRail);
    if (l == WheelState::kOnRail && r == WheelState::kOnRail) continue;
    EXPECT_EQ(l, WheelState::kDerailedField) << "at u = " << u;
    EXPECT_EQ(r, WheelState::kOnRail) << "at u = " << u;
    EXPECT_NEAR(u, 0.070, 1.1e-5);
    return;
  }
  ADD_FAILURE() << "no derailment up to 0.2 m";
}

TEST(WheelStatistics, QOverPJudgedOverItsDuration) {
  using coupled::JudgeQpRun;
  const double dt = 1e-4;
  // a rectangular pulse of height q0 over n steps (t_before = 0): duration n dt; the
  // limit at duration t < 15 ms is 0.8 x 0.015 / t = 0.012 / t
  auto pulse = [&](double q0, int n) {
    std::vector<std::pair<double, double>> r;
    for (int k = 1; k <= n; ++k) r.emplace_back(k * dt, q0);
    return JudgeQpRun(0.0, r, 0.8, 0.015);
  };
  const coupled::QpRunJudgement a = pulse(1.0, 100);  // 10 ms: limit 1.2
  EXPECT_NEAR(a.duration_s, 0.010, 1e-12);
  EXPECT_NEAR(a.worst_ratio, 1.0 / 1.2, 1e-9);
  EXPECT_FALSE(a.exceeded);
  EXPECT_TRUE(pulse(1.5, 100).exceeded);   // 1.5 > 1.2
  EXPECT_TRUE(pulse(0.85, 150).exceeded);   // sustained: 15 ms above 0.8
  EXPECT_FALSE(pulse(0.99, 120).exceeded);  // 12 ms: limit 1.0
  EXPECT_TRUE(pulse(1.01, 120).exceeded);
  // a triangle q(t) = q0 (1 - |t - T| / T) over (0, 2T): above level q for
  // d(q) = 2 T (1 - q / q0); the worst level maximises q d(q) / 0.012 at q = q0 / 2:
  // q0 = 2, T = 6 ms: d = 6 ms, ratio = 1 x 0.006 / 0.012 = 0.5; but a level must be
  // >= 0.8 and the run is only where q > 0.8: there q0 / 2 = 1 >= 0.8, so 0.5
  const double T = 0.006, h = 1e-6;
  std::vector<std::pair<double, double>> tri;
  double t_before = -1.0;
  for (double t = h; t < 2 * T; t += h) {
    const double q = 2.0 * (1.0 - std::abs(t - T) / T);
    if (q > 0.8) {
      if (t_before < 0.0) t_before = t - h;
      tri.emplace_back(t, q);
    }
  }
  const coupled::QpRunJudgement j = JudgeQpRun(t_before, tri, 0.8, 0.015);
  // sampled at h: durations are within 2 h, so the ratio within 2 h / d(q) ~ 3e-4
  EXPECT_NEAR(j.worst_ratio, 0.5, 1e-3);
  EXPECT_NEAR(j.worst_level, 1.0, 1e-3);
  EXPECT_NEAR(j.duration_s, 2 * T * (1 - 0.8 / 2.0), 2 * h);
  EXPECT_FALSE(j.exceeded);
}

TEST(WheelEventLog, AnImpactShorterThanTheOutputIntervalIsSeenPerStep) {
  WheelRailParameters p;
  auto model = std::make_shared<const WheelRail>(FlatWheel(1e11, p));
  const WheelRailContact contact({WheelsetDofs{"ws1", 0, 1, 2, 3}}, model, model, 50.0);
  // steps of 0.1 ms; the left wheel derailed, touching a guard from step 11 to 13 (0.3 ms,
  // peak 5 kN at step 12), while the output interval is 2 ms (20 steps)
  auto reading = [&](int k) {
    std::vector<WheelReading> r(2);
    r[0].state = WheelState::kDerailedField;
    r[0].input.dy = 0.12;
    if (k >= 11 && k <= 13) {
      r[0].output.guard_contact = true;
      r[0].output.guard_N = k == 12 ? 5e3 : 1e3;
    }
    return r;
  };
  WheelEventLog per_step(contact), sampled(contact);
  for (int k = 0; k <= 40; ++k) {
    per_step.Observe(k * 1e-4, reading(k));
    if (k % 20 == 0) sampled.Observe(k * 1e-4, reading(k));
  }
  EXPECT_EQ(sampled.Count("guard_impact"), 0);  // what sampling at every_s missed
  ASSERT_EQ(per_step.guard_impacts().size(), 1u);
  const GuardImpact& g = per_step.guard_impacts()[0];
  EXPECT_NEAR(g.t_start_s, 11e-4, 1e-15);
  EXPECT_NEAR(g.t_peak_s, 12e-4, 1e-15);
  EXPECT_NEAR(g.t_end_s, 14e-4, 1e-15);
  EXPECT_EQ(g.peak_N, 5e3);
  ASSERT_EQ(per_step.events().size(), 3u);  // impact, peak, rebound, in time order
  EXPECT_EQ(per_step.events()[1].what, "guard_peak");
  EXPECT_EQ(per_step.events()[1].value, 5e3);
}

TEST(WheelEventLog, ReturnToTheRailAfterLeavingTheHead) {
  WheelRailParameters p;
  p.u_d1_m = 0.07;
  p.u_d2_m = 0.09;
  auto model = std::make_shared<const WheelRail>(FlatWheel(1e11, p));
  const WheelRailContact contact({WheelsetDofs{"ws1", 0, 1, 2, 3}}, model, model, 50.0);
  // derailed field-side while still on the head (no return: it never left), then in the
  // air, then on the head outside the on-rail range (dy > u_d1: not yet), then within it
  struct Step { WheelState state; bool head; double dy; };
  const WheelState on = WheelState::kOnRail, off = WheelState::kDerailedField;
  const Step steps[] = {{on, false, 0.06},  {off, true, 0.0701}, {off, true, 0.069}, {off, false, 0.1},
                        {off, true, 0.08},  {off, true, 0.05},   {off, true, 0.04}};
  WheelEventLog log(contact);
  for (int k = 0; k < 7; ++k) {
    std::vector<WheelReading> r(2);
    r[0].state = steps[k].state;
    r[0].input.dy = steps[k].dy;
    r[0].output.head_support = r[0].output.rail_contact = steps[k].head;
    log.Observe(k * 1e-4, r);
  }
  ASSERT_EQ(log.Count("returned_to_rail"), 1);
  for (const WheelEvent& e : log.events()) {
    if (e.what == "returned_to_rail") {
      EXPECT_NEAR(e.t_s, 5e-4, 1e-15);
    }
  }
}

}  // namespace
}  // namespace rq::contact
