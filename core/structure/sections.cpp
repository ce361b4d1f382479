#include "core/structure/sections.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/verify.h"

namespace rq::structure {
namespace {

void RequirePositiveSection(const char* shape, int id, const char* name, double v) {
  if (v > 0.0) return;
  std::ostringstream os;
  os << shape << " section " << id << ": " << name << " must be > 0, got " << v;
  throw InputError(os.str());
}

}  // namespace

Section RectangleSection(int id, double b_m, double h_m) {
  RequirePositiveSection("rectangle", id, "b", b_m);
  RequirePositiveSection("rectangle", id, "h", h_m);
  const double a = std::max(b_m, h_m), c = std::min(b_m, h_m), r = c / a;
  Section s;
  s.id = id;
  s.area_m2 = b_m * h_m;
  s.iy_m4 = b_m * h_m * h_m * h_m / 12.0;
  s.iz_m4 = h_m * b_m * b_m * b_m / 12.0;
  s.j_m4 = (1.0 / 3.0 - 0.21 * r * (1.0 - r * r * r * r / 12.0)) * a * c * c * c;
  return s;
}

Section CircleSection(int id, double d_m) {
  RequirePositiveSection("circle", id, "d", d_m);
  const double pi = std::numbers::pi, d2 = d_m * d_m;
  Section s;
  s.id = id;
  s.area_m2 = pi * d2 / 4.0;
  s.iy_m4 = s.iz_m4 = pi * d2 * d2 / 64.0;
  s.j_m4 = pi * d2 * d2 / 32.0;
  return s;
}

Section PipeSection(int id, double d_out_m, double t_m) {
  RequirePositiveSection("pipe", id, "d_out", d_out_m);
  RequirePositiveSection("pipe", id, "t", t_m);
  if (2.0 * t_m > d_out_m) {
    std::ostringstream os;
    os << "pipe section " << id << ": wall t = " << t_m << " exceeds d_out / 2 = " << d_out_m / 2;
    throw InputError(os.str());
  }
  const double pi = std::numbers::pi, di = d_out_m - 2.0 * t_m;
  const double o2 = d_out_m * d_out_m, i2 = di * di;
  Section s;
  s.id = id;
  s.area_m2 = pi * (o2 - i2) / 4.0;
  s.iy_m4 = s.iz_m4 = pi * (o2 * o2 - i2 * i2) / 64.0;
  s.j_m4 = 2.0 * s.iy_m4;
  return s;
}

Section ISection(int id, double h_m, double b_m, double tf_m, double tw_m) {
  RequirePositiveSection("I", id, "h", h_m);
  RequirePositiveSection("I", id, "b", b_m);
  RequirePositiveSection("I", id, "tf", tf_m);
  RequirePositiveSection("I", id, "tw", tw_m);
  if (2.0 * tf_m >= h_m || tw_m > b_m) {
    std::ostringstream os;
    os << "I section " << id << ": needs 2 tf < h and tw <= b, got h = " << h_m << ", b = " << b_m
       << ", tf = " << tf_m << ", tw = " << tw_m;
    throw InputError(os.str());
  }
  const double hw = h_m - 2.0 * tf_m;  // clear web height
  Section s;
  s.id = id;
  s.area_m2 = 2.0 * b_m * tf_m + hw * tw_m;
  s.iy_m4 = (b_m * h_m * h_m * h_m - (b_m - tw_m) * hw * hw * hw) / 12.0;
  s.iz_m4 = (2.0 * tf_m * b_m * b_m * b_m + hw * tw_m * tw_m * tw_m) / 12.0;
  s.j_m4 = (2.0 * b_m * tf_m * tf_m * tf_m + (h_m - tf_m) * tw_m * tw_m * tw_m) / 3.0;
  return s;
}

}  // namespace rq::structure
