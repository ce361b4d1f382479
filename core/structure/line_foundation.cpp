#include "core/structure/line_foundation.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "core/structure/rail_line.h"
#include "core/verify.h"

namespace rq::structure {
namespace {

// 4-point Gauss-Legendre on [0, 1]: exact to degree 7
constexpr std::array<double, 4> kXi = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                       0.9305681557970263};
constexpr std::array<double, 4> kW = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                      0.1739274225687269};

// side-by-side tolerances of the header: lengths, directions (rad), stations
constexpr double kLengthTolerance = 1e-2;
constexpr double kAngleTolerance = 1e-2;
constexpr double kStationTolerance = 1e-2;

std::string Label(const RailLine& r) {
  std::ostringstream os;
  os << "rail line " << r.id << " (" << r.name << ")";
  return os.str();
}

[[noreturn]] void FailFoundation(const std::ostringstream& os) { throw InputError(os.str()); }

void RequireCoefficient(const RailLine& r, const char* name, double v) {
  if (std::isfinite(v) && v >= 0.0) return;
  std::ostringstream os;
  os << Label(r) << ": foundation " << name << " must be a number >= 0, got " << v;
  FailFoundation(os);
}

// elements of a and b must lie side by side (header); throws naming both lines.
void CheckSideBySide(const Model& model, const RailLine& a, const RailLine& b,
                     const std::vector<LineElement>& ea, const std::vector<LineElement>& eb) {
  std::ostringstream os;
  os << Label(a) << ": foundation to " << Label(b) << ": ";
  if (a.nodes.size() != b.nodes.size()) {
    os << a.nodes.size() << " nodes against " << b.nodes.size()
       << "; a foundation joins the lines node by node, they need as many nodes";
    FailFoundation(os);
  }
  for (std::size_t k = 0; k < ea.size(); ++k) {
    const LineElement &x = ea[k], &y = eb[k];
    const double ratio = x.length_m / y.length_m;
    const double angle = x.axes.row(0).cross(y.axes.row(0)).norm();
    if (std::fabs(ratio - 1.0) > kLengthTolerance) {
      os << "element " << k + 1 << " (nodes " << a.nodes[k] << "-" << a.nodes[k + 1] << ") is "
         << x.length_m << " m long against " << y.length_m << " m (nodes " << b.nodes[k] << "-"
         << b.nodes[k + 1] << "); the stations must match within 1 %";
      FailFoundation(os);
    }
    if (angle > kAngleTolerance || x.axes.row(0).dot(y.axes.row(0)) < 0.0) {
      os << "element " << k + 1 << " (nodes " << a.nodes[k] << "-" << a.nodes[k + 1]
         << ") is not parallel to nodes " << b.nodes[k] << "-" << b.nodes[k + 1]
         << " (sin of the angle " << angle << "); the lines must run side by side";
      FailFoundation(os);
    }
    for (int end = 0; end < 2; ++end) {
      const int na = end ? x.node_j : x.node_i, nb = end ? y.node_j : y.node_i;
      const double along = y.axes.row(0).dot(model.nodes[na].x_m - model.nodes[nb].x_m);
      if (std::fabs(along) > kStationTolerance * y.length_m) {
        os << "node " << a.nodes[k + end] << " is " << along << " m along the line from node "
           << b.nodes[k + end] << "; same-station nodes must face each other (within 1 % of "
           << y.length_m << " m)";
        FailFoundation(os);
      }
    }
  }
}

template <int N>
void AddFull(Triplets& t, const Eigen::Matrix<double, N, N>& a, const std::array<int, N>& dofs) {
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c)
      if (a(r, c) != 0.0) t.emplace_back(dofs[r], dofs[c], a(r, c));
}

}  // namespace

void AddLineFoundation(const Model& model, int line, const std::unordered_map<int, int>& node_index,
                       Triplets& k_full, Triplets& c_full) {
  const RailLine& a = model.rail_lines[line];
  RQ_VERIFY(a.foundation.has_value(), Label(a) << " has no foundation");
  const LineFoundation& f = *a.foundation;
  RequireCoefficient(a, "lateral_N_per_m2", f.lateral_N_per_m2);
  RequireCoefficient(a, "vertical_N_per_m2", f.vertical_N_per_m2);
  RequireCoefficient(a, "roll_N_per_rad", f.roll_N_per_rad);
  RequireCoefficient(a, "lateral_N_s_per_m2", f.lateral_N_s_per_m2);
  RequireCoefficient(a, "vertical_N_s_per_m2", f.vertical_N_s_per_m2);
  RequireCoefficient(a, "roll_N_s_per_rad", f.roll_N_s_per_rad);
  const Eigen::Vector3d dk(f.lateral_N_per_m2, f.vertical_N_per_m2, f.roll_N_per_rad);
  const Eigen::Vector3d dc(f.lateral_N_s_per_m2, f.vertical_N_s_per_m2, f.roll_N_s_per_rad);

  const std::vector<LineElement> ea = LineElements(model, line, node_index);
  int other = -1;
  if (f.to_line) {
    for (int l = 0; l < static_cast<int>(model.rail_lines.size()); ++l)
      if (model.rail_lines[l].id == *f.to_line) other = l;
    std::ostringstream os;
    if (other < 0)
      os << Label(a) << ": foundation to_line " << *f.to_line << " is not a rail line";
    else if (other == line)
      os << Label(a) << ": foundation to_line is the line itself";
    if (!os.str().empty()) FailFoundation(os);
  }
  std::vector<LineElement> eb;
  if (other >= 0) {
    eb = LineElements(model, other, node_index);
    CheckSideBySide(model, a, model.rail_lines[other], ea, eb);
  }

  using Matrix24 = Eigen::Matrix<double, 24, 24>;
  for (std::size_t k = 0; k < ea.size(); ++k) {
    const LineElement& e = ea[k];
    Matrix24 ke = Matrix24::Zero(), ce = Matrix24::Zero();
    // line a's node axis in b's section at the two ends, and the projection P
    Eigen::Vector3d off_i = Eigen::Vector3d::Zero(), off_j = Eigen::Vector3d::Zero();
    Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
    if (other >= 0) {
      const LineElement& b = eb[k];
      off_i = b.axes * (model.nodes[e.node_i].x_m - model.nodes[b.node_i].x_m);
      off_j = b.axes * (model.nodes[e.node_j].x_m - model.nodes[b.node_j].x_m);
      p << e.axes.row(1).dot(b.axes.row(1)), e.axes.row(1).dot(b.axes.row(2)), 0.0,
          e.axes.row(2).dot(b.axes.row(1)), e.axes.row(2).dot(b.axes.row(2)), 0.0, 0.0, 0.0,
          e.axes.row(0).dot(b.axes.row(0));
    }
    for (int g = 0; g < 4; ++g) {
      Eigen::Matrix<double, 3, 24> bm = Eigen::Matrix<double, 3, 24>::Zero();
      bm.leftCols<12>() = GlobalSectionShape(e, kXi[g], 0.0, 0.0);
      if (other >= 0) {
        const Eigen::Vector3d off = (1.0 - kXi[g]) * off_i + kXi[g] * off_j;
        bm.rightCols<12>() = -p * GlobalSectionShape(eb[k], kXi[g], off[1], off[2]);
      }
      const double w = kW[g] * e.length_m;
      ke.noalias() += w * bm.transpose() * dk.asDiagonal() * bm;
      ce.noalias() += w * bm.transpose() * dc.asDiagonal() * bm;
    }
    std::array<int, 24> dofs{};
    const std::array<int, 4> nodes = {e.node_i, e.node_j, other >= 0 ? eb[k].node_i : 0,
                                      other >= 0 ? eb[k].node_j : 0};
    for (int n = 0; n < 4; ++n)
      for (int d = 0; d < kDofsPerNode; ++d)
        dofs[kDofsPerNode * n + d] = kDofsPerNode * nodes[n] + d;
    if (other >= 0) {
      AddFull<24>(k_full, ke, dofs);
      AddFull<24>(c_full, ce, dofs);
    } else {
      std::array<int, 12> d12{};
      std::copy(dofs.begin(), dofs.begin() + 12, d12.begin());
      const Eigen::Matrix<double, 12, 12> k12 = ke.topLeftCorner<12, 12>();
      const Eigen::Matrix<double, 12, 12> c12 = ce.topLeftCorner<12, 12>();
      AddFull<12>(k_full, k12, d12);
      AddFull<12>(c_full, c12, d12);
    }
  }
}

}  // namespace rq::structure
