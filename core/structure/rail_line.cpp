#include "core/structure/rail_line.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/structure/beam_element.h"
#include "core/verify.h"

namespace rq::structure {
namespace {

std::string LineLabel(int id, const std::string& name) {
  std::ostringstream os;
  os << "rail line " << id << " (" << name << ")";
  return os.str();
}

[[noreturn]] void FailRailLine(const std::ostringstream& os) { throw InputError(os.str()); }

double ShearParameter(double e, double i, double g, double shear_area, double l) {
  return shear_area > 0.0 ? 12.0 * e * i / (g * shear_area * l * l) : 0.0;
}

// the element and xi at s; elements in order, their s0 ascending.
LineStation LocateOn(const std::vector<LineElement>& elements, double length, int id,
                     const std::string& name, double s) {
  const double slack = 1e-9 * length;
  if (!(s >= -slack && s <= length + slack)) {
    std::ostringstream os;
    os << LineLabel(id, name) << ": s = " << s << " m is outside the line (0 to " << length
       << " m)";
    FailRailLine(os);
  }
  s = std::clamp(s, 0.0, length);
  // the last element whose s0 <= s
  const auto it = std::upper_bound(elements.begin(), elements.end(), s,
                                   [](double v, const LineElement& e) { return v < e.s0_m; });
  const int k = std::max(0, static_cast<int>(it - elements.begin()) - 1);
  const LineElement& e = elements[k];
  return {k, std::clamp((s - e.s0_m) / e.length_m, 0.0, 1.0)};
}

}  // namespace

Eigen::Matrix3d RailLineAxes(const RailLine& line, const Eigen::Vector3d& xi,
                             const Eigen::Vector3d& xj) {
  return BeamAxes(line.id, xi, xj, line.up.cross(xj - xi));
}

std::vector<LineElement> LineElements(const Model& model, int line,
                                      const std::unordered_map<int, int>& node_index) {
  RQ_VERIFY(line >= 0 && line < static_cast<int>(model.rail_lines.size()),
            "rail line index " << line << " is not in 0.." << model.rail_lines.size() - 1);
  const RailLine& r = model.rail_lines[line];
  const std::string label = LineLabel(r.id, r.name);
  std::ostringstream os;
  if (r.nodes.size() < 2) {
    os << label << ": needs at least 2 nodes, got " << r.nodes.size();
    FailRailLine(os);
  }
  const Material* mat = nullptr;
  for (const Material& m : model.materials)
    if (m.id == r.material) mat = &m;
  const Section* sec = nullptr;
  for (const Section& s : model.sections)
    if (s.id == r.section) sec = &s;
  if (!mat || !sec) {
    os << label << ": " << (mat ? "section " : "material ") << (mat ? r.section : r.material)
       << " is not defined";
    FailRailLine(os);
  }
  const bool timoshenko = sec->shear_area_y_m2 > 0.0 || sec->shear_area_z_m2 > 0.0;
  const double g = timoshenko ? ShearModulus(*mat) : 0.0;
  std::vector<LineElement> out;
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < r.nodes.size(); ++k) {
    LineElement e;
    for (int end = 0; end < 2; ++end) {
      const auto it = node_index.find(r.nodes[k + end]);
      if (it == node_index.end()) {
        os << label << ": node " << r.nodes[k + end] << " is not defined";
        FailRailLine(os);
      }
      (end == 0 ? e.node_i : e.node_j) = it->second;
    }
    const Eigen::Vector3d& xi = model.nodes[e.node_i].x_m;
    const Eigen::Vector3d& xj = model.nodes[e.node_j].x_m;
    e.axes = RailLineAxes(r, xi, xj);
    e.s0_m = s;
    e.x0_m = xi;
    e.length_m = (xj - xi).norm();
    e.phi_y =
        ShearParameter(mat->youngs_modulus_Pa, sec->iz_m4, g, sec->shear_area_y_m2, e.length_m);
    e.phi_z =
        ShearParameter(mat->youngs_modulus_Pa, sec->iy_m4, g, sec->shear_area_z_m2, e.length_m);
    s += e.length_m;
    out.push_back(e);
  }
  return out;
}

SectionShape LocalSectionShape(const LineElement& e, double xi, double y_m, double z_m) {
  const double l = e.length_m, x = xi, x2 = x * x, x3 = x2 * x;
  // the Timoshenko (phi > 0) or Hermite (phi = 0) functions Nw of beam_element.h
  const auto nw = [&](double phi) {
    const double mu = 1.0 / (1.0 + phi);
    return Eigen::Vector4d(mu * (1 - 3 * x2 + 2 * x3 + phi * (1 - x)),
                           mu * l * (x - 2 * x2 + x3 + 0.5 * phi * (x - x2)),
                           mu * (3 * x2 - 2 * x3 + phi * x),
                           mu * l * (-x2 + x3 - 0.5 * phi * (x - x2)));
  };
  const Eigen::Vector4d nv = nw(e.phi_y), nz = nw(e.phi_z);
  SectionShape s = SectionShape::Zero();
  // v: (v1, theta_z1, v2, theta_z2) = local DOFs 1, 5, 7, 11
  s(0, 1) = nv[0];
  s(0, 5) = nv[1];
  s(0, 7) = nv[2];
  s(0, 11) = nv[3];
  // w: (w1, -theta_y1, w2, -theta_y2) = local DOFs 2, 4, 8, 10
  s(1, 2) = nz[0];
  s(1, 4) = -nz[1];
  s(1, 8) = nz[2];
  s(1, 10) = -nz[3];
  // theta_x: local DOFs 3, 9
  const double t1 = 1.0 - x, t2 = x;
  s(2, 3) = t1;
  s(2, 9) = t2;
  s(0, 3) = -z_m * t1;
  s(0, 9) = -z_m * t2;
  s(1, 3) = y_m * t1;
  s(1, 9) = y_m * t2;
  return s;
}

SectionShape GlobalSectionShape(const LineElement& e, double xi, double y_m, double z_m) {
  const SectionShape local = LocalSectionShape(e, xi, y_m, z_m);
  SectionShape g;
  for (int b = 0; b < 4; ++b) g.middleCols<3>(3 * b) = local.middleCols<3>(3 * b) * e.axes;
  return g;
}

// --- RailLineMap -------------------------------------------------------------------------

RailLineMap::RailLineMap(const Model& model, const AssembledStructure& s, int line_id)
    : line_id_(line_id), n_free_(s.size()) {
  int line = -1;
  for (int l = 0; l < static_cast<int>(model.rail_lines.size()); ++l)
    if (model.rail_lines[l].id == line_id) line = l;
  if (line < 0) {
    std::ostringstream os;
    os << "rail line " << line_id << " is not defined";
    FailRailLine(os);
  }
  const int n_full = kDofsPerNode * static_cast<int>(model.nodes.size());
  RQ_VERIFY(s.full_to_free.rows() == n_full,
            "the structure has " << s.full_to_free.rows() << " full DOFs, the model " << n_full
                                 << ": it was not assembled from this model");
  const RailLine& r = model.rail_lines[line];
  name_ = r.name;
  elements_ = LineElements(model, line, s.node_index);
  length_m_ = elements_.back().s0_m + elements_.back().length_m;

  // the rows of T of the line's nodes, selected in one sparse product
  const int n_line = static_cast<int>(r.nodes.size());
  Triplets sel;
  for (int k = 0; k < n_line; ++k) {
    const int idx = s.node_index.at(r.nodes[k]);
    for (int d = 0; d < kDofsPerNode; ++d)
      sel.emplace_back(kDofsPerNode * k + d, kDofsPerNode * idx + d, 1.0);
  }
  SparseMatrix select(kDofsPerNode * n_line, n_full);
  select.setFromTriplets(sel.begin(), sel.end());
  node_rows_ = select * s.full_to_free;
  node_rows_.makeCompressed();
}

std::vector<double> RailLineMap::StationsM() const {
  std::vector<double> out;
  for (const LineElement& e : elements_) out.push_back(e.s0_m);
  out.push_back(length_m_);
  return out;
}

LineStation RailLineMap::Locate(double s_m) const {
  return LocateOn(elements_, length_m_, line_id_, name_, s_m);
}

Eigen::Matrix3d RailLineMap::Axes(double s_m) const { return elements_[Locate(s_m).element].axes; }

Eigen::Vector3d RailLineMap::Position(double s_m, double y_m, double z_m) const {
  const LineStation at = Locate(s_m);
  const LineElement& e = elements_[at.element];
  // the chord point at xi, then the section offset along local y and z
  return e.x0_m + e.axes.row(0).transpose() * (at.xi * e.length_m) +
         y_m * e.axes.row(1).transpose() + z_m * e.axes.row(2).transpose();
}

SparseMatrix RailLineMap::Map(double s_m, double y_m, double z_m) const {
  const LineStation at = Locate(s_m);
  const SparseMatrix shape =
      GlobalSectionShape(elements_[at.element], at.xi, y_m, z_m).sparseView();
  // element k's nodes are line nodes k and k + 1: rows 6k .. 6k + 11
  SparseMatrix a = shape * node_rows_.middleRows(kDofsPerNode * at.element, 12);
  a.prune(0.0);
  return a;
}

Eigen::Vector3d RailLineMap::SectionDisplacement(const Vector& q, double s_m, double y_m,
                                                 double z_m) const {
  RQ_VERIFY(q.size() == n_free_, "q has " << q.size() << " entries, the structure " << n_free_);
  const LineStation at = Locate(s_m);
  const Eigen::Matrix<double, 12, 1> d = node_rows_.middleRows(kDofsPerNode * at.element, 12) * q;
  return GlobalSectionShape(elements_[at.element], at.xi, y_m, z_m) * d;
}

Vector RailLineMap::GeneralizedForce(double s_m, double y_m, double z_m,
                                     const Eigen::Vector3d& load) const {
  const LineStation at = Locate(s_m);
  const Eigen::Matrix<double, 12, 1> d =
      GlobalSectionShape(elements_[at.element], at.xi, y_m, z_m).transpose() * load;
  return node_rows_.middleRows(kDofsPerNode * at.element, 12).transpose() * d;
}

// --- RailLineModalMap --------------------------------------------------------------------

RailLineModalMap::RailLineModalMap(const RailLineMap& line, const Matrix& phi)
    : line_id_(line.line_id()),
      name_(line.name()),
      length_m_(line.length_m()),
      elements_(line.elements()) {
  if (phi.rows() != line.n_free()) {
    std::ostringstream os;
    os << LineLabel(line_id_, name_) << ": mode shapes have " << phi.rows()
       << " rows, the structure " << line.n_free() << " free DOFs";
    FailRailLine(os);
  }
  const Matrix node_modes = line.NodeRows() * phi;  // (6 n_line_nodes x n_modes), global
  const int n_el = static_cast<int>(elements_.size());
  n_modes_ = static_cast<int>(phi.cols());
  local_.resize(12, static_cast<Eigen::Index>(n_el) * n_modes_);
  for (int e = 0; e < n_el; ++e)
    for (int b = 0; b < 4; ++b)
      local_.block(3 * b, static_cast<Eigen::Index>(e) * n_modes_, 3, n_modes_).noalias() =
          elements_[e].axes * node_modes.middleRows(kDofsPerNode * e + 3 * b, 3);
}

LineStation RailLineModalMap::Locate(double s_m) const {
  return LocateOn(elements_, length_m_, line_id_, name_, s_m);
}

void RailLineModalMap::Evaluate(double s_m, double y_m, double z_m, Eigen::Ref<Matrix> out) const {
  RQ_VERIFY(out.rows() == 3 && out.cols() == n_modes(),
            "out is " << out.rows() << " x " << out.cols() << ", expected 3 x " << n_modes());
  const LineStation at = Locate(s_m);
  const SectionShape s = LocalSectionShape(elements_[at.element], at.xi, y_m, z_m);
  // the 14 non-zeros of S (LocalSectionShape) against each mode's 12 contiguous rows
  const double* b = local_.data() + 12 * static_cast<Eigen::Index>(at.element) * n_modes_;
  for (int m = 0; m < n_modes_; ++m, b += 12) {
    out(0, m) = s(0, 1) * b[1] + s(0, 5) * b[5] + s(0, 7) * b[7] + s(0, 11) * b[11] +
                s(0, 3) * b[3] + s(0, 9) * b[9];
    out(1, m) = s(1, 2) * b[2] + s(1, 4) * b[4] + s(1, 8) * b[8] + s(1, 10) * b[10] +
                s(1, 3) * b[3] + s(1, 9) * b[9];
    out(2, m) = s(2, 3) * b[3] + s(2, 9) * b[9];
  }
}

Matrix RailLineModalMap::Map(double s_m, double y_m, double z_m) const {
  Matrix out(3, n_modes());
  Evaluate(s_m, y_m, z_m, out);
  return out;
}

Eigen::Vector3d RailLineModalMap::SectionDisplacement(const Vector& eta, double s_m, double y_m,
                                                      double z_m) const {
  RQ_VERIFY(eta.size() == n_modes(),
            "eta has " << eta.size() << " entries, " << n_modes() << " modes");
  const LineStation at = Locate(s_m);
  const Eigen::Matrix<double, 12, 1> d = Block(at.element) * eta;
  return LocalSectionShape(elements_[at.element], at.xi, y_m, z_m) * d;
}

Vector RailLineModalMap::GeneralizedForce(double s_m, double y_m, double z_m,
                                          const Eigen::Vector3d& load) const {
  const LineStation at = Locate(s_m);
  const Eigen::Matrix<double, 12, 1> d =
      LocalSectionShape(elements_[at.element], at.xi, y_m, z_m).transpose() * load;
  return Block(at.element).transpose() * d;
}

}  // namespace rq::structure
