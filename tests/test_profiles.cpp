// tests/test_profiles.cpp: wheel/rail profiles, readers and the contact geometry table,
// against closed forms and published values (EN 13715, EN 15302 Annex E).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "railquake_config.h"
#include "core/contact/contact_geometry.h"
#include "studies/io/profile_io.h"
#include "core/contact/profile_presets.h"
#include "core/verify.h"
#include "verification/profile_checks.h"

using namespace rq::contact;
namespace fs = std::filesystem;

namespace {

std::string Fixture(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "rq_test_profiles";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// the InputError message of f(), or "" when it does not throw
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const rq::InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kShared = "/work/shared/data/profiles";

std::string Simpack(int type, const std::string& points, bool close = true) {
  std::string s = "! test\n  header.begin\n    version = 1\n    type = " + std::to_string(type) +
                  "   ! kind\n  header.end\n  spline.begin\n    units.len.f = +1.0e+03\n"
                  "    mirror.y = 0\n    point.begin\n" + points;
  if (close) s += "    point.end\n  spline.end\n";
  return s;
}

}  // namespace

// ---- geometry of arc/line chains against the circle and the line -------------------------
TEST(Profiles, ArcChainMatchesCircle) {
  const double r = 0.3, a = 0.3;
  const Profile p = Profile::FromSegments("crown", -r * std::sin(a), -r * (1 - std::cos(a)),
                                          std::tan(a), {ProfileSegment::ArcAngle(r, 2 * a)});
  EXPECT_NEAR(p.YMin(), -r * std::sin(a), 1e-15);
  EXPECT_NEAR(p.YMax(), r * std::sin(a), 1e-15);
  for (double y : {-0.08, -0.02, 0.0, 0.05, 0.088}) {
    const double zc = -(r - std::sqrt(r * r - y * y)), sc = -y / std::sqrt(r * r - y * y);
    EXPECT_NEAR(p.Z(y), zc, 1e-14) << y;
    EXPECT_NEAR(p.Slope(y), sc, 1e-12) << y;
    EXPECT_NEAR(p.Curvature(y), -1.0 / r, 1e-12) << y;
  }
}

TEST(Profiles, LineArcLineChainAndRotation) {
  // line slope 0.1 for 10 mm, concave arc R -0.05 over 10 mm lateral, then a line: the end
  // slope follows sin(theta1) = sin(theta0) + dy / |R|
  const double t0 = std::atan(0.1), len = 0.01;
  const Profile p = Profile::FromSegments(
      "lal", 0.0, 0.0, 0.1,
      {ProfileSegment::Line(len), ProfileSegment::ArcDy(-0.05, 0.01), ProfileSegment::Line(0.01)});
  const double y1 = len * std::cos(t0), z1 = len * std::sin(t0);
  EXPECT_NEAR(p.Z(y1), z1, 1e-15);
  const double t1 = std::asin(std::sin(t0) + 0.01 / 0.05);
  EXPECT_NEAR(std::atan(p.Slope(y1 + 0.01 + 1e-4)), t1, 1e-12);
  EXPECT_NEAR(p.Curvature(y1 + 0.005), 1.0 / 0.05, 1e-9);
  // rotation by phi turns every tangent by phi
  const double phi = std::atan(1.0 / 40.0);
  const Profile q = p.Rotated(phi, 0.0, 0.0);
  EXPECT_NEAR(std::atan(q.Slope(q.YMin() + 1e-4)), t0 + phi, 1e-12);
  EXPECT_NEAR(q.Z(0.0), 0.0, 1e-15);
}

TEST(Profiles, SplineTableOfCircleHasCircleCurvature) {
  // 0.5 mm points on R 80 mm: the natural spline's curvature is within 0.5 % away from the
  // ends (its end condition z'' = 0 is wrong for a circle and decays over a few knots)
  const double r = 0.08;
  std::vector<double> y, z;
  for (int i = -60; i <= 60; ++i) {
    y.push_back(i * 5e-4);
    z.push_back(std::sqrt(r * r - y.back() * y.back()) - r);
  }
  const Profile p = Profile::FromPoints("circle table", y, z);
  for (double yy : {-0.015, 0.0, 0.00925, 0.02}) {
    EXPECT_NEAR(p.Z(yy), std::sqrt(r * r - yy * yy) - r, 1e-9);
    EXPECT_NEAR(p.Curvature(yy), -1.0 / r, 0.005 / r) << yy;
  }
}

// ---- refusals -----------------------------------------------------------------------------
TEST(Profiles, RefusesBadChains) {
  auto kink = ProfileSegment::Line(0.01);
  kink.start_angle = 0.1;  // previous segment ends at slope 0
  EXPECT_NE(ErrorOf([&] { Profile::FromSegments("k", 0, 0, 0, {ProfileSegment::Line(0.01), kink}); })
                .find("segment 2: slope discontinuity"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Profile::FromSegments("v", 0, 0, 0, {ProfileSegment::ArcDy(0.01, 0.02)}); })
                .find("turns past vertical"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Profile::FromSegments("b", 0, 0, 0, {ProfileSegment::Line(-0.01)}); })
                .find("folds over itself"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Profile::FromSegments("n", NAN, 0, 0, {ProfileSegment::Line(0.01)}); })
                .find("not finite"),
            std::string::npos);
}

TEST(Profiles, RefusesBadTables) {
  EXPECT_NE(ErrorOf([] { Profile::FromPoints("few", {0, 1e-3}, {0, 0}); }).find("too few points: 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { Profile::FromPoints("nan", {0, 1e-3, 2e-3}, {0, NAN, 0}); })
                .find("point 2 is not a finite number"),
            std::string::npos);
  // a fold in the middle (10 mm steps) is refused, with the point
  const std::string e = ErrorOf([] {
    Profile::FromPoints("fold", {0, .01, .02, .03, .015, .04, .05, .06, .07}, {0, 0, 0, 0, 0, 0, 0, 0, 0});
  });
  EXPECT_NE(e.find("profile 'fold': y not strictly monotone at point 5"), std::string::npos) << e;
}

TEST(Profiles, TrimsVerticalFlangeBack) {
  // a wheel whose first points climb the vertical flange back face: trimmed, and said so
  std::vector<double> y = {-0.070, -0.070, -0.0699, -0.060, -0.050, -0.040, 0.0, 0.05};
  std::vector<double> z = {-0.005, -0.010, -0.015, -0.028, -0.020, -0.005, 0.0, 0.002};
  const Profile p = Profile::FromPoints("flange back", y, z);
  EXPECT_NEAR(p.YMin(), -0.0699, 1e-12);
  ASSERT_EQ(p.Notes().size(), 1u);
  EXPECT_NE(p.Notes()[0].find("trimmed 2 point(s) at y_min"), std::string::npos) << p.Notes()[0];
}

TEST(Profiles, TwoColumnReaderAndItsRefusals) {
  const std::string ok = Fixture("ok.txt", "# y z in mm, z down\n% other comment\n! third\n\n"
                                           "-10, 1.0\n0\t0\n10 -1.0\n20 -2.0\n");
  TwoColumnOptions o;
  o.z_down = true;
  const Profile p = ReadTwoColumnProfile(ok, o);
  EXPECT_NEAR(p.YMin(), -0.010, 1e-15);
  EXPECT_NEAR(p.Z(0.020), 0.002, 1e-15);  // z flipped and in m
  const std::string bad = Fixture("bad.txt", "# c\n0 0\n1 x\n2 0\n");
  EXPECT_NE(ErrorOf([&] { ReadTwoColumnProfile(bad); }).find("bad.txt:3: expected two numbers"),
            std::string::npos);
  const std::string three = Fixture("three.txt", "0 0\n1 0 5\n2 0\n");
  EXPECT_NE(ErrorOf([&] { ReadTwoColumnProfile(three); }).find("three.txt:2:"), std::string::npos);
  const std::string fold = Fixture("fold.txt", "0 0\n10 0\n20 0\n30 0\n15 0\n40 0\n50 0\n60 0\n70 0\n");
  EXPECT_NE(ErrorOf([&] { ReadTwoColumnProfile(fold); }).find("not strictly monotone at line 5"),
            std::string::npos)
      << ErrorOf([&] { ReadTwoColumnProfile(fold); });
  EXPECT_NE(ErrorOf([] { ReadTwoColumnProfile("/nonexistent/x.txt"); }).find("cannot open"),
            std::string::npos);
}

TEST(Profiles, SimpackReaderAndItsRefusals) {
  const std::string pts = "    ! y z\n-20 2.0\n0 0.0 1.0\n20 1.0\n30 3.0\n";
  const SimpackProfile s = ReadSimpackProfile(Fixture("ok.prr", Simpack(0, pts)));
  EXPECT_EQ(s.type, 0);
  EXPECT_EQ(s.n_points, 4);
  EXPECT_NEAR(s.profile.Z(0.020), -0.001, 1e-15);  // SIMPACK z down -> up, mm -> m
  EXPECT_NE(ErrorOf([&] { ReadSimpackProfile(Fixture("trunc.prw", Simpack(1, pts, false))); })
                .find("truncated: the point block begun at line 9 has no point.end"),
            std::string::npos)
      << ErrorOf([&] { ReadSimpackProfile(Fixture("trunc.prw", Simpack(1, pts, false))); });
  EXPECT_NE(ErrorOf([&] { ReadSimpackProfile(Fixture("type.prw", Simpack(2, pts))); })
                .find("expected 0 (rail) or 1 (wheel)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadSimpackProfile(Fixture("pt.prw", Simpack(1, "-20 2\n0 zz\n20 1\n"))); })
                .find("pt.prw:11: expected 'y z [weight]'"),
            std::string::npos)
      << ErrorOf([&] { ReadSimpackProfile(Fixture("pt.prw", Simpack(1, "-20 2\n0 zz\n20 1\n"))); });
  EXPECT_NE(ErrorOf([&] { ReadSimpackProfile(Fixture("nohead.prw", "-20 2\n0 0\n")); })
                .find("nohead.prw:1: unexpected line"),
            std::string::npos);
}

TEST(Profiles, JsonDescriptionAndItsRefusals) {
  const nlohmann::json j = {{"name", "crown"}, {"units", "mm"},
                            {"chain", {{"start", {-50.0, -4.2}}, {"start_slope", 0.17},
                                       {"segments", {{{"arc", 300.0}, {"angle_deg", 19.0}}}}}},
                            {"reference", "rail_top"}};
  const Profile p = ProfileFromJson(j, "test");
  EXPECT_NEAR(p.Top()[1], 0.0, 1e-12);
  EXPECT_NEAR(p.Curvature(0.0), -1.0 / 0.3, 1e-9);
  nlohmann::json b = j;
  b["units"] = "inch";
  EXPECT_NE(ErrorOf([&] { ProfileFromJson(b, "p.json"); }).find("p.json/units"), std::string::npos);
  b = j;
  b["chain"]["segments"][0].erase("angle_deg");
  EXPECT_NE(ErrorOf([&] { ProfileFromJson(b, "p.json"); }).find("p.json/chain/segments/0"),
            std::string::npos);
  // the shipped JSON presets describe the same profiles as the code presets (their numbers
  // are rounded to 1e-6 mm / 1e-6 deg: limit 1e-6 m)
  const std::pair<const char*, Profile> presets[] = {{"s1002.json", S1002Wheel()},
                                                     {"uic60_1in40.json", Uic60Rail()},
                                                     {"jis60_1in40.json", Jis60Rail()},
                                                     {"shinkansen_arc.json", ShinkansenArcWheel()}};
  for (const auto& [f, ref] : presets) {
    const fs::path path = fs::path(RAILQUAKE_SOURCE_DIR) / "data/profiles" / f;
    if (!fs::exists(path)) continue;  // source tree not at hand
    const Profile q = LoadProfileJson(path.string());
    for (double y = std::max(q.YMin(), ref.YMin()); y <= std::min(q.YMax(), ref.YMax()); y += 1e-4)
      ASSERT_NEAR(q.Z(y), ref.Z(y), 1e-6) << f << " y " << y;
  }
}

// ---- presets against closed forms and the published files -----------------------------
TEST(Profiles, S1002PresetSectionsMatchTheStandard) {
  const Profile w = S1002Wheel();
  // tape line: F(0) = 0; section A is the 1:15 chamfer; section E is the 70 deg flange face
  EXPECT_NEAR(w.Z(0.0), 0.0, 1e-9);
  EXPECT_NEAR(w.Slope(0.045), 1.0 / 15.0, 1e-6);
  EXPECT_NEAR(std::atan(w.Slope(-0.0391)) * 180 / M_PI, 70.0, 0.01);
  // flange tip: section G centre -55 mm, z = -(16 + 12) mm
  EXPECT_NEAR(w.Z(-0.055), -0.028, 1e-6);
  EXPECT_NEAR(FlangeAngle(w) * 180 / M_PI, std::atan(2.747477419) * 180 / M_PI, 0.1);
}

TEST(Profiles, RealFilesParseAndMatchThePresets) {
  if (!fs::exists(kShared + "/MBench_S1002_v3.prw")) GTEST_SKIP() << "no " << kShared;
  const SimpackProfile w = ReadSimpackProfile(kShared + "/MBench_S1002_v3.prw");
  const SimpackProfile r = ReadSimpackProfile(kShared + "/MBench_UIC60_v3.prr");
  EXPECT_EQ(w.type, 1);
  EXPECT_EQ(r.type, 0);
  EXPECT_EQ(w.n_points, 399);  // README: 399 points
  EXPECT_EQ(r.n_points, 495);  // README: 495 points
  // S1002: file and EN 13715 polynomial, both tape-line referenced. limit 0.05 mm: the
  // file's points are 0.4 mm apart on a profile whose curvature reaches 1/12 mm.
  const Profile ws = S1002Wheel();
  double dw = 0;
  for (double y = -0.060; y <= 0.055; y += 1e-4) dw = std::max(dw, std::abs(w.profile.Z(y) - ws.Z(y)));
  std::printf("S1002 file vs EN 13715 polynomial: max |dz| = %.4f mm over y = -60..55 mm\n", dw * 1e3);
  EXPECT_LT(dw, 0.05e-3);
  // UIC60: file (already canted 1:40) against the canted preset, aligned at the crown top
  const Profile rf = r.profile.RailTopAtZero(), rs = Uic60Rail(1.0 / 40.0);
  const double shift = rs.Top()[0] - rf.Top()[0];
  const Profile ra = rf.Shifted(shift, 0.0);
  double dr = 0;
  for (double y = -0.033; y <= 0.033; y += 1e-4) dr = std::max(dr, std::abs(ra.Z(y) - rs.Z(y)));
  std::printf("UIC60 file vs R300/R80/R13 preset: max |dz| = %.4f mm over y = -33..33 mm (file y shift %.3f mm)\n",
              dr * 1e3, shift * 1e3);
  EXPECT_LT(dr, 0.1e-3);
}

// ---- contact geometry -----------------------------------------------------------------
TEST(ContactGeometry, PureConeHasConicityGamma) {
  const double gamma = 0.05;
  const Profile cone = Profile::FromSegments("cone", -0.06, -0.06 * gamma, gamma,
                                             {ProfileSegment::Line(0.12 * std::sqrt(1 + gamma * gamma))});
  ContactGeometryOptions o;
  o.dy_max_m = 0.02;
  const ContactGeometryTable t(cone, Uic60Rail(), WheelsetTrack{}, o);
  // Klingel: a cone of slope gamma has tan gamma_e = gamma for every amplitude. limits: the
  // table's linear interpolation is exact for the linear Delta r; quadrature error < 1e-3
  for (double a : {0.002, 0.003, 0.005}) {
    EXPECT_NEAR(EquivalentConicityKlingel(t, a), gamma, 1e-3 * gamma) << a;
    EXPECT_NEAR(EquivalentConicityHarmonic(t, a), gamma, 1e-3 * gamma) << a;
    EXPECT_NEAR(EquivalentConicityRegression(t, a), gamma, 1e-3 * gamma) << a;
  }
  // the contact sits where the rail's slope equals the cone's
  const ContactCandidates c = t.Evaluate(0.0013);
  ASSERT_NE(c.Active(), nullptr);
  EXPECT_NEAR(std::tan(c.Active()->angle_rad), gamma, 1e-4);
}

TEST(ContactGeometry, En15302CaseE1ReferenceConicity) {
  if (!fs::exists(kShared + "/R-UIC519A_wheel.dat")) GTEST_SKIP() << "no " << kShared;
  const Profile w = ReadTwoColumnProfile(kShared + "/R-UIC519A_wheel.dat");
  const Profile r = ReadTwoColumnProfile(kShared + "/S-UIC519A_rail.dat").RailTopAtZero();
  const ContactGeometryTable t(w, r, WheelsetTrack{1.43516, 0.014, 1.360, 0.070, 0.460});
  // EN 15302:2008 Annex E, case E1 (R-UIC519-A wheels, S-UIC519-A rail, 920 mm, gauge
  // 1435.16 mm) reference tan gamma_e; tolerance Annex F: +-min(0.05, 0.5 tan gamma_e)
  const double ref[][2] = {{1, 0.125}, {2, 0.155}, {3, 0.188}, {4, 0.216}, {5, 0.254}, {6, 0.303}};
  for (const auto& rv : ref) {
    const double k = EquivalentConicityKlingel(t, rv[0] * 1e-3);
    std::printf("E1 y_hat %.0f mm: Klingel %.4f harmonic %.4f regression %.4f  EN 15302 ref %.3f\n",
                rv[0], k, EquivalentConicityHarmonic(t, rv[0] * 1e-3),
                EquivalentConicityRegression(t, rv[0] * 1e-3), rv[1]);
    EXPECT_NEAR(k, rv[1], std::min(0.05, 0.5 * rv[1]));
  }
}

TEST(ContactGeometry, S1002Uic60FlangeAngleAndTwoPointContact) {
  const WheelRailPair pair = S1002Uic60Pair();
  const ContactGeometryTable t(pair);
  std::printf("S1002/UIC60 1:40: e0 = %.3f mm, z_offset = %.3f mm, u_d2 = %.2f mm, rows %zu\n",
              t.Placement().e0_m * 1e3, t.Placement().z_offset_m * 1e3, t.U_d2() * 1e3, t.Rows());
  std::printf("S1002/UIC60 1:40 1435/1360 tan gamma_e(3 mm): Klingel %.4f harmonic %.4f regression %.4f\n",
              EquivalentConicityKlingel(t, 0.003), EquivalentConicityHarmonic(t, 0.003),
              EquivalentConicityRegression(t, 0.003));
  // undeformed wheel just touches at d_y = 0 (d_y = 0 falls between grid nodes: the linear
  // interpolation of the gap over 0.1 mm, slope ~ tan(alpha) d_y, leaves < 0.1 um)
  const ContactCandidates c0 = t.Evaluate(0.0);
  ASSERT_NE(c0.Active(), nullptr);
  EXPECT_NEAR(c0.Active()->gap_m, 0.0, 1e-7);
  const ContactCandidates d0 = FindContacts(pair.wheel, pair.rail, t.Placement(), 0.46, 0.0);
  EXPECT_NEAR(d0.Active()->gap_m, 0.0, 1e-12);
  // flange contact reaches the S1002 flange angle, atan(2.747477419) = 70.0 deg (EN 13715)
  EXPECT_NEAR(t.MaxContactAngle() * 180 / M_PI, std::atan(2.747477419) * 180 / M_PI, 0.1);
  // two-point contact, both candidates at the same gap, near the flangeway clearance
  // (1435 - 1360)/2 - 32.5 mm = 5.0 mm (S1002 flange thickness 32.5 mm); limit 1.5 mm, the
  // flange root touches before the face would
  double dy2 = NAN;
  for (double dy = 0.001; dy < 0.015; dy += 1e-5) {
    const ContactCandidates c = t.Evaluate(dy);
    if (c.flange.present && c.flange.angle_rad > 0.2 && (!c.tread.present || c.flange.gap_m <= c.tread.gap_m)) {
      dy2 = dy;
      const ContactCandidates b = t.Evaluate(dy - 1e-5);
      ASSERT_TRUE(b.tread.present && b.flange.present);
      EXPECT_NEAR(b.tread.gap_m, b.flange.gap_m, 2e-6);
      break;
    }
  }
  std::printf("S1002/UIC60 two-point contact at d_y = %.2f mm (clearance estimate 5.0 mm)\n", dy2 * 1e3);
  EXPECT_NEAR(dy2, 0.005, 0.0015);
  // beyond the flange tip, the flange no longer holds: contact angle back below 45 deg
  EXPECT_LT(t.Evaluate(0.060).Active()->angle_rad, M_PI / 4);
}

TEST(ContactGeometry, TableInterpolatesAndClamps) {
  const WheelRailPair pair = S1002Uic60Pair();
  const ContactGeometryTable t(pair);
  // at a grid node the table holds the direct evaluation (identity)
  const double dy = t.DyMin() + 500 * t.Step();
  const ContactCandidates d = FindContacts(pair.wheel, pair.rail, t.Placement(), pair.track.nominal_radius_m, dy);
  const ContactCandidates e = t.Evaluate(dy);
  ASSERT_EQ(d.tread.present, e.tread.present);
  EXPECT_NEAR(d.tread.gap_m, e.tread.gap_m, 1e-12);
  EXPECT_FALSE(e.clamped);
  EXPECT_TRUE(t.Evaluate(t.DyMax() + 0.01).clamped);
  EXPECT_TRUE(t.Evaluate(t.DyMin() - 0.01).clamped);
  EXPECT_NEAR(t.DyMin(), -t.U_d2(), 1e-15);
  EXPECT_DOUBLE_EQ(t.U_d1(), 0.070);
  // u_d2 from the geometry: the wheel's field-side end (60 mm for S1002) passes the rail's
  // gauge point: e0 + 0.060 - y_g
  EXPECT_NEAR(t.U_d2(), t.Placement().e0_m + 0.060 - RailGaugePointY(pair.rail, 0.014), 1e-12);
}

TEST(ContactGeometry, ShinkansenPresetIsUsable) {
  const ContactGeometryTable t(ShinkansenPair());
  std::printf("Shinkansen arc/JIS60: flange angle %.2f deg, tan gamma_e(3 mm) Klingel %.4f\n",
              t.MaxContactAngle() * 180 / M_PI, EquivalentConicityKlingel(t, 0.003));
  EXPECT_NEAR(t.MaxContactAngle() * 180 / M_PI, 70.0, 0.1);  // the design figure
}

TEST(ContactGeometry, VerificationChecksPass) {
  // the checks on the shared profile files (Manchester benchmark, EN 15302) are not
  // exercised where ../shared/data is absent (a CI clone): the report then fails them, as it
  // must; this test holds every other check and skips those, saying so
  const char* env = std::getenv("RAILQUAKE_SHARED_DATA");  // as ProfileChecks finds them
  const std::string shared = std::string(env ? env : "/work/shared/data") + "/profiles";
  int skipped = 0;
  for (const auto& c : rq::verification::ProfileChecks()) {
    std::printf("[%s] %s: %.6g vs %.6g (%s)\n", c.group.c_str(), c.name.c_str(), c.computed,
                c.expected, c.reference.c_str());
    if (!c.exercised && !fs::exists(shared)) {
      ++skipped;
      continue;
    }
    EXPECT_TRUE(c.Passed()) << c.name;
  }
  if (skipped > 0) GTEST_SKIP() << skipped << " checks need " << shared << ", which is absent";
}
