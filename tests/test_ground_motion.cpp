// ground-motion records: the piecewise-linear history against closed forms (a constant
// and a ramp are represented exactly, so their integrals are exact to rounding), the
// sine's taper against its formula, each reader on small fixtures written here (and
// every refusal with its line), the "ground_motion" JSON object, and the real files of
// ../shared/data/records against the peaks their README states (skipped when absent).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "railquake_config.h"
#include "core/excitation/ground_motion.h"
#include "studies/io/record_readers.h"
#include "core/excitation/sine_wave.h"
#include "core/verify.h"
#include "studies/io/ground_motion_file.h"
#include "studies/io/json_reader.h"

namespace rq {
namespace {

namespace fs = std::filesystem;
using excitation::AccelerationUnit;
using excitation::GroundMotion;
constexpr double kG = 9.80665;

// a scratch folder of this process's own, removed at exit
const fs::path& Scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("rq_test_ground_motion_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// the InputError's message, or a failure when there is none
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

// ------------------------------------------------------------------ GroundMotion

TEST(GroundMotion, ConstantIntegratesToTheClosedForm) {
  // a = c on [t0, t0 + T]: v = c tau, d = c tau^2 / 2; after T: v = cT, d = cT^2/2 + cT (t - t0 -
  // T)
  const double c = 1.7, dt = 0.02, t0 = 0.5;
  const GroundMotion g(dt, std::vector<double>(51, c), t0);  // T = 1 s
  EXPECT_DOUBLE_EQ(g.duration_s(), 1.0);
  EXPECT_DOUBLE_EQ(g.end_s(), 1.5);
  for (double tau : {0.0, 0.013, 0.25, 0.5071, 0.999, 1.0}) {
    EXPECT_NEAR(g.Acceleration(t0 + tau), c, 1e-15) << tau;
    EXPECT_NEAR(g.Velocity(t0 + tau), c * tau, 1e-14) << tau;
    EXPECT_NEAR(g.Displacement(t0 + tau), 0.5 * c * tau * tau, 1e-14) << tau;
  }
  EXPECT_EQ(g.Acceleration(t0 - 1e-6), 0.0);
  EXPECT_EQ(g.Velocity(t0 - 0.1), 0.0);
  EXPECT_EQ(g.Displacement(t0 - 0.1), 0.0);
  EXPECT_EQ(g.Acceleration(1.5 + 1e-6), 0.0);
  EXPECT_NEAR(g.Velocity(3.0), c, 1e-14);
  EXPECT_NEAR(g.Displacement(3.0), 0.5 * c + c * 1.5, 1e-13);
}

TEST(GroundMotion, RampIntegratesToTheClosedForm) {
  // a = r tau is piecewise linear itself: v = r tau^2 / 2, d = r tau^3 / 6 at every t
  const double r = 3.0, dt = 0.01;
  std::vector<double> a(201);
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = r * k * dt;
  const GroundMotion g(dt, a);
  for (double tau : {0.0031, 0.5, 0.77777, 1.23456, 1.9999, 2.0}) {
    EXPECT_NEAR(g.Acceleration(tau), r * tau, 1e-13) << tau;
    EXPECT_NEAR(g.Velocity(tau), r * tau * tau / 2, 1e-13) << tau;
    EXPECT_NEAR(g.Displacement(tau), r * tau * tau * tau / 6, 1e-13) << tau;
  }
  // after the end: the acceleration is zero, the velocity stays
  EXPECT_NEAR(g.Velocity(2.5), r * 2.0, 1e-12);
  EXPECT_NEAR(g.Displacement(2.5), r * 8.0 / 6 + r * 2.0 * 0.5, 1e-12);
}

TEST(GroundMotion, InterpolationIsExactAtSamplesAndLinearBetween) {
  std::vector<double> a{0.3, -1.1, 2.5, 0.0, -0.7, 4.2, 1e-3};
  const double dt = 0.01, t0 = 0.3;
  const GroundMotion g(dt, a, t0);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(g.Acceleration(t0 + k * dt), a[k]) << k;
  // far from the origin too: sample 4 of a record starting at 1000 s
  const GroundMotion late(dt, a, 1000.0);
  EXPECT_EQ(late.Acceleration(1000.0 + 4 * dt), a[4]);
  EXPECT_EQ(late.Acceleration(1000.0 + 6 * dt), a[6]);
  for (std::size_t k = 0; k + 1 < a.size(); ++k) {
    EXPECT_NEAR(g.Acceleration(t0 + (k + 0.5) * dt), 0.5 * (a[k] + a[k + 1]), 1e-12) << k;
    EXPECT_NEAR(g.Acceleration(t0 + (k + 0.25) * dt), 0.75 * a[k] + 0.25 * a[k + 1], 1e-12) << k;
  }
  // the velocity at the samples is the trapezoidal sum (exact for a linear segment)
  double v = 0;
  for (std::size_t k = 1; k < a.size(); ++k) {
    v += 0.5 * dt * (a[k - 1] + a[k]);
    EXPECT_NEAR(g.Velocity(t0 + k * dt), v, 1e-15) << k;
  }
  const auto p = g.Peak();
  EXPECT_EQ(p.index, 5u);
  EXPECT_EQ(p.value_m_s2, 4.2);
  EXPECT_NEAR(p.time_s, t0 + 5 * dt, 1e-15);
  EXPECT_EQ(g.pga_m_s2(), 4.2);
  const GroundMotion neg(dt, {0.0, -3.0, 2.0});
  EXPECT_EQ(neg.Peak().value_m_s2, -3.0);
  EXPECT_EQ(neg.pga_m_s2(), 3.0);
}

// a = sin(w t) sampled at dt: the piecewise-linear interpolant is second-order, so the
// velocity and displacement errors against (1 - cos w t) / w and (t - sin(w t) / w) / w
// fall by 4 when dt halves (observed order 2, within 0.1 at these steps).
TEST(GroundMotion, IntegralsOfASampledSineConvergeAtSecondOrder) {
  const double w = 2 * std::numbers::pi, T = 2.0;
  auto errors = [&](double dt) {
    const int n = static_cast<int>(std::lround(T / dt)) + 1;
    std::vector<double> a(n);
    for (int k = 0; k < n; ++k) a[k] = std::sin(w * k * dt);
    const GroundMotion g(dt, a);
    double ev = 0, ed = 0;
    for (double t = 0.0137; t < T; t += 0.0731) {
      ev = std::max(ev, std::fabs(g.Velocity(t) - (1 - std::cos(w * t)) / w));
      ed = std::max(ed, std::fabs(g.Displacement(t) - (t - std::sin(w * t) / w) / w));
    }
    return std::pair{ev, ed};
  };
  const auto [v1, d1] = errors(0.02);
  const auto [v2, d2] = errors(0.01);
  const auto [v3, d3] = errors(0.005);
  const double pv = std::log2(v2 / v3), pd = std::log2(d2 / d3);
  std::printf(
      "sampled sine: velocity errors %.3g %.3g %.3g (order %.2f), displacement %.3g %.3g %.3g "
      "(order %.2f)\n",
      v1, v2, v3, pv, d1, d2, d3, pd);
  EXPECT_NEAR(std::log2(v1 / v2), 2.0, 0.1);
  EXPECT_NEAR(pv, 2.0, 0.1);
  EXPECT_NEAR(std::log2(d1 / d2), 2.0, 0.1);
  EXPECT_NEAR(pd, 2.0, 0.1);
}

TEST(GroundMotion, ScaleAndShift) {
  const GroundMotion g(0.1, {1.0, 2.0, -4.0});
  const GroundMotion s = g.Scaled(-0.5).StartingAt(2.0);
  EXPECT_EQ(s.Acceleration(2.1), -1.0);
  EXPECT_EQ(s.Acceleration(2.2), 2.0);
  EXPECT_EQ(s.Acceleration(0.1), 0.0);
  EXPECT_EQ(s.pga_m_s2(), 2.0);
  EXPECT_HAS(ErrorOf([] { GroundMotion(0.0, {1.0}); }), "dt: expected a number > 0, got 0");
  EXPECT_HAS(ErrorOf([] { GroundMotion(0.1, {}); }), "expected at least one acceleration value");
  EXPECT_HAS(ErrorOf([] { GroundMotion(0.1, {1.0, NAN}); }), "value 2 is not finite");
}

TEST(GroundMotion, BaselineCorrectionRemovesAPolynomialVelocityTrend) {
  // a = a0 + 2 b tau has v = a0 tau + b tau^2: the quadratic fit takes all of it,
  // the linear fit all of a constant's.
  const double dt = 0.01, a0 = 0.4, b = -0.3;
  std::vector<double> lin(301), con(301, a0);
  for (std::size_t k = 0; k < lin.size(); ++k) lin[k] = a0 + 2 * b * k * dt;
  const GroundMotion q = GroundMotion(dt, lin).BaselineCorrected(2);
  const GroundMotion l = GroundMotion(dt, con).BaselineCorrected(1);
  for (double t : {0.0, 0.731, 1.5, 3.0}) {
    EXPECT_NEAR(q.Acceleration(t), 0.0, 1e-12) << t;
    EXPECT_NEAR(q.Velocity(t), 0.0, 1e-12) << t;
    EXPECT_NEAR(l.Acceleration(t), 0.0, 1e-12) << t;
  }
  // one full sine of velocity, v = sin(2 pi tau / T): the fit removes only its projection
  // onto tau and tau^2, so the two velocities differ by a quadratic through 0, and a
  // second correction finds nothing left to remove.
  std::vector<double> s(401);
  const double T = 4.0, w = 2 * std::numbers::pi / T;
  for (std::size_t k = 0; k < s.size(); ++k) s[k] = w * std::cos(w * k * dt);
  const GroundMotion raw(dt, s), cor = raw.BaselineCorrected(2);
  // the difference of the velocities is a quadratic through 0: its third difference is 0
  auto dv = [&](double t) { return raw.Velocity(t) - cor.Velocity(t); };
  EXPECT_NEAR(dv(0.0), 0.0, 1e-15);
  EXPECT_NEAR(dv(3.0) - 3 * dv(2.0) + 3 * dv(1.0) - dv(0.0), 0.0, 1e-12);
  EXPECT_GT(std::fabs(dv(3.0)), 1e-3);  // it did remove something
  const GroundMotion twice = cor.BaselineCorrected(2);
  for (double t : {0.5, 1.7, 3.9}) EXPECT_NEAR(twice.Velocity(t), cor.Velocity(t), 1e-12) << t;
}

// ------------------------------------------------------------------ SineWave taper

TEST(SineWaveTaper, ZeroTaperIsTheSeedSine) {
  const excitation::SineWave a{5.4, 1.0, 5, 0.2}, b{5.4, 1.0, 5, 0.2, 0.0};
  for (double t : {0.0, 0.3, 0.45, 1.7, 5.2, 5.3})
    EXPECT_EQ(b.Acceleration(t),
              5.4 * std::sin(2 * std::numbers::pi * (t - 0.2)) * (t >= 0.2 && t <= 5.2 ? 1.0 : 0.0))
        << t;
  EXPECT_EQ(a.Acceleration(1.33), b.Acceleration(1.33));
}

TEST(SineWaveTaper, CosineRampInAndOut) {
  // T = 0.8 s ramps on a 5 s, 5-wave sine from t0 = 1: w = (1 - cos(pi e / T)) / 2,
  // e = the distance to the nearer end
  const double T = 0.8, t0 = 1.0, A = 2.0;
  const excitation::SineWave w{A, 1.0, 5, t0, T};
  w.Validate();
  EXPECT_EQ(w.Window(t0), 0.0);
  EXPECT_NEAR(w.Window(t0 + T / 2), 0.5, 1e-15);
  EXPECT_NEAR(w.Window(t0 + T / 4), (1 - std::cos(std::numbers::pi / 4)) / 2, 1e-15);
  EXPECT_EQ(w.Window(t0 + T), 1.0);
  EXPECT_EQ(w.Window(t0 + 2.5), 1.0);
  EXPECT_NEAR(w.Window(t0 + 5 - T / 4), (1 - std::cos(std::numbers::pi / 4)) / 2, 1e-14);
  EXPECT_NEAR(w.Window(t0 + 5), 0.0, 1e-15);
  EXPECT_EQ(w.Window(t0 + 5.01), 0.0);
  const double t = t0 + 0.13;
  EXPECT_NEAR(
      w.Acceleration(t),
      (1 - std::cos(std::numbers::pi * 0.13 / T)) / 2 * A * std::sin(2 * std::numbers::pi * 0.13),
      1e-14);
  EXPECT_NEAR(w.Acceleration(t0 + 1.25), A, 1e-14);  // full amplitude between the ramps
  const excitation::SineWave bad{A, 1.0, 5, t0, 2.6};
  EXPECT_HAS(ErrorOf([&] { bad.Validate(); }),
             "taper_s: expected a number in [0, waves / frequency_hz / 2], got 2.6");
}

// ------------------------------------------------------------------ PEER AT2

const char* const kAt2Values =
    "  .1000000E-01 -.2000000E-01  .3000000E-01 -.4000000E-01  .5000000E-01\n"
    "  -.1500000E+00  .7000000E-01\n";
const double kAt2G[] = {0.01, -0.02, 0.03, -0.04, 0.05, -0.15, 0.07};

void ExpectAt2(const GroundMotion& g, double dt) {
  ASSERT_EQ(g.size(), 7u);
  EXPECT_DOUBLE_EQ(g.dt_s(), dt);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ(g.values_m_s2()[k], kAt2G[k] * kG) << k;
  EXPECT_DOUBLE_EQ(g.pga_m_s2(), 0.15 * kG);
  EXPECT_EQ(g.info().units, "g");
}

TEST(PeerAt2, ReadsTheLegacyHeader) {
  const auto f = Write(
      "legacy.AT2",
      std::string("PEER STRONG MOTION DATABASE RECORD. PROCESSING BY PACIFIC ENGINEERING.\n"
                  "TEST EVENT 1/1/40, STATION A, 180\n"
                  "ACCELERATION TIME HISTORY IN UNITS OF G. FILTER POINTS: HP=0.2 Hz LP=15.0 Hz\n"
                  "NPTS=  7, DT= .01000 SEC\n") +
          kAt2Values);
  const GroundMotion g = excitation::ReadPeerAt2(f);
  ExpectAt2(g, 0.01);
  EXPECT_EQ(g.info().name, "TEST EVENT 1/1/40, STATION A, 180");
}

TEST(PeerAt2, ReadsTheNgaWest2AndWest1HeadersAndCrlf) {
  const std::string head =
      "PEER NGA STRONG MOTION DATABASE RECORD\nTest-01, 1/17/1994, Station B, 090\n"
      "ACCELERATION TIME SERIES IN UNITS OF G\n";
  ExpectAt2(excitation::ReadPeerAt2(
                Write("w2.AT2", head + "NPTS=      7, DT=   .0050 SEC,          \n" + kAt2Values)),
            0.005);
  ExpectAt2(
      excitation::ReadPeerAt2(Write("w1.AT2", head + "7    0.0200    NPTS, DT\n" + kAt2Values)),
      0.02);
  ExpectAt2(excitation::ReadPeerAt2(Write("tight.AT2", head + "npts=7,dt=.0100sec\n" + kAt2Values)),
            0.01);
  std::string crlf = head + "NPTS=   7, DT=   0.025 SEC\n" + kAt2Values;
  for (std::size_t p = 0; (p = crlf.find('\n', p)) != std::string::npos; p += 2)
    crlf.replace(p, 1, "\r\n");
  ExpectAt2(excitation::ReadPeerAt2(Write("crlf.AT2", crlf)), 0.025);
}

TEST(PeerAt2, RefusesMalformedAndTruncatedFiles) {
  const std::string h3 =
      "PEER NGA STRONG MOTION DATABASE RECORD\nX\nACCELERATION TIME SERIES IN UNITS OF G\n";
  auto err = [](const std::string& name, const std::string& text) {
    const auto f = Write(name, text);
    return ErrorOf([&] { excitation::ReadPeerAt2(f); });
  };
  // truncated: 8 promised, 7 there, the last values on line 6
  std::string m = err("trunc.AT2", h3 + "NPTS=   8, DT=   .0050 SEC,\n" + kAt2Values);
  EXPECT_HAS(m,
             "trunc.AT2: line 6: expected NPTS = 8 values (line 4), got 7 by the end of the file");
  m = err("long.AT2", h3 + "NPTS=   6, DT=   .0050 SEC,\n" + kAt2Values);
  EXPECT_HAS(m, "long.AT2: line 6: expected NPTS = 6 values (line 4), got more: value 7");
  m = err("nan.AT2", h3 + "NPTS=   3, DT=   .0050 SEC,\n .1E-01 0.x2 .3\n");
  EXPECT_HAS(m, "nan.AT2: line 5: expected a number, got \"0.x2\"");
  m = err("hdr.AT2", h3 + "NPTS 3 DT .005\n .1 .2 .3\n");
  EXPECT_HAS(m,
             "hdr.AT2: line 4: expected \"NPTS= <n>, DT= <dt> SEC\" or \"<n> <dt> NPTS, DT\", got "
             "\"NPTS 3 DT .005\"");
  m = err("dt0.AT2", h3 + "NPTS=   3, DT=   0 SEC\n .1 .2 .3\n");
  EXPECT_HAS(m, "dt0.AT2: line 4: expected DT > 0");
  m = err("vel.AT2",
          "PEER NGA STRONG MOTION DATABASE RECORD\nX\nVELOCITY TIME SERIES IN UNITS OF CM/S\n"
          "NPTS=   3, DT=   .0050 SEC,\n .1 .2 .3\n");
  EXPECT_HAS(m, "vel.AT2: line 3: expected \"ACCELERATION ... IN UNITS OF G\"");
  m = err("cms2.AT2",
          "PEER\nX\nACCELERATION TIME SERIES IN UNITS OF CM/S/S\nNPTS=   3, DT=   .0050 SEC,\n .1 "
          ".2 .3\n");
  EXPECT_HAS(m, "cms2.AT2: line 3: expected acceleration in units of G, got");
  m = err("short.AT2", "PEER\nX\n");
  EXPECT_HAS(m,
             "short.AT2: line 3: expected the 4 header lines of a PEER AT2 file, got the end of "
             "the file after 2 lines");
  EXPECT_HAS(ErrorOf([] { excitation::ReadPeerAt2((Scratch() / "none.AT2").string()); }),
             "none.AT2: cannot open the file");
}

// ------------------------------------------------------------------ K-NET

// 10 counts at 10 Hz around a DC offset of 100; 1000(gal)/1000000 = 0.001 gal a count, so
// the peak 200 counts from the mean is 0.2 gal
std::string KnetHeader(const std::string& duration = "1",
                       const std::string& scale = "1000(gal)/1000000") {
  return "Origin Time       1996/08/11 03:12:00\n"
         "Lat.              38.920\n"
         "Long.             140.630\n"
         "Depth. (km)       7\n"
         "Mag.              5.9\n"
         "Station Code      TST001\n"
         "Station Lat.      39.6069\n"
         "Station Long.     140.3213\n"
         "Station Height(m) 34\n"
         "Record Time       1996/08/11 03:12:39\n"
         "Sampling Freq(Hz) 10Hz\n"
         "Duration Time(s)  " +
         duration +
         "\n"
         "Dir.              E-W\n"
         "Scale Factor      " +
         scale +
         "\n"
         "Max. Acc. (gal)   0.200\n"
         "Last Correction   1996/08/11 03:00:00\n"
         "Memo.             a fixture\n";
}
const char* const kKnetCounts =
    "     100      150       50      300     -100      110       90      130 \n"
    "      70      100 \n";
const double kKnetGal[] = {0, 0.05, -0.05, 0.2, -0.2, 0.01, -0.01, 0.03, -0.03, 0};

TEST(Knet, RemovesTheOffsetAndScalesTheCounts) {
  const auto r = excitation::ReadKnet(Write("ok.knet", KnetHeader() + kKnetCounts));
  ASSERT_EQ(r.motion.size(), 10u);
  EXPECT_DOUBLE_EQ(r.motion.dt_s(), 0.1);
  EXPECT_DOUBLE_EQ(r.offset_counts, 100.0);
  EXPECT_DOUBLE_EQ(r.scale_gal_per_count, 1e-3);
  EXPECT_EQ(r.header_max_acc_gal, 0.2);
  EXPECT_EQ(r.station, "TST001");
  EXPECT_EQ(r.direction, "E-W");
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_NEAR(r.motion.values_m_s2()[k], kKnetGal[k] * 0.01, 1e-17) << k;
  EXPECT_NEAR(r.motion.pga_m_s2() * 100, r.header_max_acc_gal, 1e-15);
  EXPECT_EQ(r.motion.info().units, "gal");
}

TEST(Knet, RefusesMalformedAndTruncatedFiles) {
  auto err = [](const std::string& name, const std::string& text) {
    const auto f = Write(name, text);
    return ErrorOf([&] { excitation::ReadKnet(f); });
  };
  std::string h = KnetHeader();
  std::string m = err("nomemo.knet", h.substr(0, h.find("Memo.")));
  EXPECT_HAS(m,
             "nomemo.knet: line 17: expected the header line \"Memo.\" before the counts, got the "
             "end of the file");
  // a line of 5 in the middle: damaged
  m = err("mid.knet", h + "     100      150       50      300     -100\n      70      100 \n");
  EXPECT_HAS(m,
             "mid.knet: line 18: expected 8 counts a line (K-NET writes 8 a line up to the last), "
             "got 5 before more counts on line 19");
  m = err("real.knet", h + "     100      150.5 \n");
  EXPECT_HAS(m, "real.knet: line 18: expected an integer count, got \"150.5\"");
  // the header says 3 s at 10 Hz, the file holds 10 counts: truncated
  m = err("short.knet", KnetHeader("3") + kKnetCounts);
  EXPECT_HAS(m,
             "short.knet: line 19: expected about 30 counts (Duration Time(s) 3 on line 12 x 10 "
             "Hz), got 10 by the end of the file");
  m = err("scale.knet", KnetHeader("1", "2000/8388608") + kKnetCounts);
  EXPECT_HAS(m,
             "scale.knet: line 14: expected a scale factor like \"2000(gal)/8388608\", got "
             "\"2000/8388608\"");
  std::string noscale = h;
  noscale.erase(noscale.find("Scale Factor"),
                noscale.find("Max. Acc.") - noscale.find("Scale Factor"));
  m = err("noscale.knet", noscale + kKnetCounts);
  EXPECT_HAS(
      m,
      "noscale.knet: line 16: expected a \"Scale Factor\" header line before \"Memo.\", got none");
  m = err("other.knet", "PEER NGA STRONG MOTION DATABASE RECORD\n");
  EXPECT_HAS(m, "other.knet: line 1: expected a K-NET header line");
  m = err("empty.knet", h);
  EXPECT_HAS(m, "empty.knet: line 18: expected counts after \"Memo.\", got none");
}

// ------------------------------------------------------------------ text / CSV

TEST(TextRecord, OneColumnWithCommentsBlankLinesAndCrlf) {
  const auto f = Write(
      "one.txt", "# a comment\r\n% another\r\n! and another\r\n\r\n0.1\r\n -0.25\r\n\r\n0.05\r\n");
  const GroundMotion g = excitation::ReadTextRecord(f, {0.02, 1, AccelerationUnit::kG});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g.values_m_s2()[1], -0.25 * kG);
  EXPECT_DOUBLE_EQ(g.dt_s(), 0.02);
  EXPECT_EQ(g.info().units, "g");
}

TEST(TextRecord, CsvColumnsWithAHeaderRow) {
  const auto f = Write("three.csv", "time,ax,ay\n0.00, 1.0, -10\n0.01, 2.0, 20\n0.02, 3.0, 30.5\n");
  const GroundMotion y = excitation::ReadTextRecord(f, {0.01, 3, AccelerationUnit::kGal});
  ASSERT_EQ(y.size(), 3u);
  EXPECT_DOUBLE_EQ(y.values_m_s2()[0], -0.10);
  EXPECT_DOUBLE_EQ(y.values_m_s2()[2], 0.305);
  const GroundMotion x = excitation::ReadTextRecord(f, {0.01, 2, AccelerationUnit::kMPerS2});
  EXPECT_EQ(x.values_m_s2()[1], 2.0);
  const auto bom = Write("bom.csv",
                         "\xEF\xBB\xBF"
                         "0.5;1.5\n2.5;3.5\n");  // Excel: BOM, semicolons
  const GroundMotion b = excitation::ReadTextRecord(bom, {0.01, 1, AccelerationUnit::kMPerS2});
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.values_m_s2()[0], 0.5);
  const auto t = Write("tabs.txt", "1\t\t2\n3\t\t4\n");
  EXPECT_EQ(excitation::ReadTextRecord(t, {0.01, 2, AccelerationUnit::kMPerS2}).values_m_s2()[1],
            4.0);
}

TEST(TextRecord, RefusesBadRows) {
  auto err = [](const std::string& name, const std::string& text, int column) {
    const auto f = Write(name, text);
    return ErrorOf([&] { excitation::ReadTextRecord(f, {0.01, column, AccelerationUnit::kGal}); });
  };
  EXPECT_HAS(err("cut.txt", "% x\n1 2\n3 4\n5\n", 1),
             "cut.txt: line 4: expected 2 columns (as on line 2), got 1");
  EXPECT_HAS(err("bad.txt", "1 2\n3 x4\n", 2),
             "bad.txt: line 2: expected a number in column 2, got \"x4\"");
  EXPECT_HAS(err("col.txt", "1 2\n3 4\n", 3),
             "col.txt: line 1: expected at least 3 columns (column 3 was asked for), got 2");
  EXPECT_HAS(err("none.txt", "# only\n# comments\n", 1),
             "none.txt: line 3: expected at least one row of values, got none");
  EXPECT_HAS(err("empty.csv", "1,,3\n", 2),
             "empty.csv: line 1: expected a number in column 2, got \"\"");
  // a mistyped first value is not taken for a column header
  EXPECT_HAS(err("typo.txt", "# one column\n0.1x\n0.2\n", 1),
             "typo.txt: line 2: expected a number in column 1, got \"0.1x\"");
  EXPECT_HAS(ErrorOf([] {
               excitation::ReadTextRecord("x.txt", {0.0, 1, AccelerationUnit::kG});
             }),
             "x.txt: dt_s: expected a number > 0, got 0");
}

// ------------------------------------------------------------------ the JSON object

GroundMotionDescription ParseText(const std::string& json, const std::string& study) {
  const nlohmann::json j = nlohmann::json::parse(json);
  JsonObject gm(j, study, "/ground_motion");
  return ParseGroundMotion(gm, study);
}

TEST(GroundMotionFile, OneSineComponent) {
  const auto d = ParseText(R"({"direction": "y", "sine": {"amplitude_m_s2": 5.4, "frequency_hz": 1,
                               "waves": 5, "start_s": 0.2, "taper_s": 0.5}})",
                           "study.json");
  ASSERT_EQ(d.components.size(), 1u);
  EXPECT_EQ(d.components[0].axis, 1);
  ASSERT_TRUE(d.components[0].sine.has_value());
  EXPECT_EQ(d.components[0].sine->taper_s, 0.5);
  const auto loaded = LoadGroundMotion(d);
  EXPECT_NEAR(loaded[0].acceleration_m_s2(0.2 + 1.25), 5.4, 1e-12);
}

TEST(GroundMotionFile, TwoComponentsWithARecordRelativeToTheStudy) {
  fs::create_directories(Scratch() / "study" / "rec");
  Write("study/rec/two.csv", "# NS, EW in gal\n10, -20\n30, 40\n-50, 60\n");
  const std::string study = (Scratch() / "study" / "s.json").string();
  const auto d = ParseText(R"({"components": [
      {"direction": "y", "record": {"file": "rec/two.csv", "format": "text", "column": 2,
                                    "dt_s": 0.01, "units": "gal", "scale": 2.0, "start_s": 1.0}},
      {"direction": "z", "sine": {"amplitude_m_s2": 1, "frequency_hz": 2, "waves": 1}}]})",
                           study);
  ASSERT_EQ(d.components.size(), 2u);
  EXPECT_EQ(d.components[0].axis, 1);
  EXPECT_EQ(d.components[1].axis, 2);
  EXPECT_EQ(d.components[0].record->file, (Scratch() / "study" / "rec" / "two.csv").string());
  const auto loaded = LoadGroundMotion(d);
  // column 2, times 2, in m/s^2, from t = 1 s
  EXPECT_DOUBLE_EQ(loaded[0].acceleration_m_s2(1.0), -0.40);
  EXPECT_DOUBLE_EQ(loaded[0].acceleration_m_s2(1.02), 1.20);
  EXPECT_EQ(loaded[0].acceleration_m_s2(0.5), 0.0);
  ASSERT_TRUE(loaded[0].record.has_value());
  EXPECT_NEAR(loaded[1].acceleration_m_s2(0.125), 1.0, 1e-15);
}

TEST(GroundMotionFile, RefusesWithTheJsonPath) {
  auto err = [](const std::string& json) { return ErrorOf([&] { ParseText(json, "s.json"); }); };
  const std::string sine = R"("sine": {"amplitude_m_s2": 1, "frequency_hz": 1, "waves": 2})";
  EXPECT_HAS(err(R"({"direction": "y", )" + sine + R"(, "record": {}})"),
             "s.json: /ground_motion/record: expected exactly one of \"sine\" and \"record\"");
  EXPECT_HAS(err(R"({"direction": "y"})"),
             "s.json: /ground_motion/sine: expected exactly one of \"sine\" and \"record\", got "
             "nothing (missing)");
  EXPECT_HAS(err(R"({"direction": "w", )" + sine + "}"),
             "s.json: /ground_motion/direction: expected one of \"x\", \"y\", \"z\", got \"w\"");
  EXPECT_HAS(err(R"({"direction": "y", "components": []})"),
             "s.json: /ground_motion/direction: expected either \"components\" or one component's "
             "keys, not both");
  EXPECT_HAS(err(R"({"components": [{"direction": "y", )" + sine + R"(}, {"direction": "y", )" +
                 sine + "}]}"),
             "s.json: /ground_motion/components: expected one component per direction (\"y\" is "
             "given twice)");
  EXPECT_HAS(
      err(R"({"direction": "y", "sine": {"amplitude_m_s2": 1, "frequency_hz": 1, "waves": 2, "taper_s": 1.5}})"),
      "s.json: /ground_motion/sine/taper_s: expected a ramp of at most half the waves' duration");
  EXPECT_HAS(
      err(R"({"direction": "y", "record": {"file": "a.AT2", "format": "at2", "dt_s": 0.01}})"),
      "s.json: /ground_motion/record/dt_s: expected no \"dt_s\" for format \"at2\"");
  EXPECT_HAS(
      err(R"({"direction": "y", "record": {"file": "a.txt", "format": "text", "units": "g"}})"),
      "s.json: /ground_motion/record/dt_s: expected a number > 0, got nothing (missing)");
  EXPECT_HAS(
      err(R"({"direction": "y", "record": {"file": "a.txt", "format": "text", "dt_s": 0.01, "units": "cm/s2"}})"),
      "s.json: /ground_motion/record/units: expected one of \"g\", \"gal\", \"m/s2\", got "
      "\"cm/s2\"");
  EXPECT_HAS(err(R"({"direction": "y", "record": {"file": "a.txt", "format": "csv"}})"),
             "s.json: /ground_motion/record/format: expected one of \"at2\", \"knet\", \"text\", "
             "got \"csv\"");
  EXPECT_HAS(err(R"({"direction": "y", "record": {"file": "a.AT2", "format": "at2", "scal": 2}})"),
             "s.json: /ground_motion/record/scal: unknown key");
  // a reader's error keeps the study's path in front of the record file's line
  const std::string study = (Scratch() / "s2.json").string();
  Write("broken.AT2", "PEER\nX\nACCELERATION IN UNITS OF G\nNPTS=  3, DT= .01 SEC\n .1 .2\n");
  const auto d =
      ParseText(R"({"direction": "z", "record": {"file": "broken.AT2", "format": "at2"}})", study);
  EXPECT_HAS(ErrorOf([&] { LoadGroundMotion(d); }),
             "s2.json: /ground_motion/record/file: " + (Scratch() / "broken.AT2").string() +
                 ": line 5: expected NPTS = 3 values (line 4), got 2");
}

// ------------------------------------------------------------------ the real files

// ../shared/data/records, from the source tree or the working folder; empty when absent
fs::path RecordsDir() {
  for (const fs::path& p :
       {fs::path(RAILQUAKE_SOURCE_DIR) / ".." / "shared" / "data" / "records",
        fs::path("/work/shared/data/records")})
    if (fs::is_directory(p)) return p;
  return {};
}

TEST(RealRecords, ElCentroAt2PeakIs0313g) {
  const fs::path dir = RecordsDir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data/records is absent";
  const GroundMotion g = excitation::ReadPeerAt2((dir / "IELC180.AT2").string());
  EXPECT_EQ(g.size(), 4000u);  // README: NPTS = 4000, DT = 0.01 s
  EXPECT_DOUBLE_EQ(g.dt_s(), 0.01);
  const double pga_g = g.pga_m_s2() / kG;
  std::printf("IELC180.AT2: PGA %.5f g at %.2f s (README 0.313 g)\n", pga_g, g.Peak().time_s);
  EXPECT_NEAR(pga_g, 0.313, 0.005 * 0.313);
}

TEST(RealRecords, KnetPeakAfterOffsetRemovalIsTheHeaderMaxAcc) {
  const fs::path dir = RecordsDir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data/records is absent";
  const auto r = excitation::ReadKnet((dir / "AKT0139608110312.EW.knet").string());
  EXPECT_EQ(r.motion.size(), 5900u);  // README: 5900 counts at 100 Hz
  EXPECT_DOUBLE_EQ(r.motion.dt_s(), 0.01);
  EXPECT_EQ(r.header_max_acc_gal, 4.383);  // README
  const double peak_gal = r.motion.pga_m_s2() * 100;
  std::printf("AKT013 EW: peak %.4f gal after removing %.2f counts (header Max. Acc. %.3f gal)\n",
              peak_gal, r.offset_counts, r.header_max_acc_gal);
  EXPECT_NEAR(peak_gal, 4.383, 0.005 * 4.383);
}

TEST(RealRecords, KobeTwoColumnsInGal) {
  const fs::path dir = RecordsDir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data/records is absent";
  const std::string f = (dir / "kobe_JMA_NS_EW.txt").string();
  const double ref[] = {825.0, 619.0};  // README: peaks NS / EW in gal
  for (int c = 1; c <= 2; ++c) {
    const GroundMotion g = excitation::ReadTextRecord(f, {0.005, c, AccelerationUnit::kGal});
    EXPECT_EQ(g.size(), 6000u);
    const double peak_gal = g.pga_m_s2() * 100;
    std::printf("kobe column %d: peak %.1f gal (README %.0f)\n", c, peak_gal, ref[c - 1]);
    EXPECT_NEAR(peak_gal, ref[c - 1], 0.005 * ref[c - 1]);
  }
}

}  // namespace
}  // namespace rq
