#include "core/structure/assembly.h"

#include <sstream>

#include "core/structure/beam_element.h"
#include "core/structure/truss_element.h"
#include "core/verify.h"

namespace rq::structure {
namespace {

[[noreturn]] void Fail(const std::ostringstream& os) { throw InputError(os.str()); }

template <typename T>
std::unordered_map<int, const T*> IndexById(const std::vector<T>& items, const char* kind) {
  std::unordered_map<int, const T*> out;
  for (const T& it : items)
    if (!out.emplace(it.id, &it).second) {
      std::ostringstream os;
      os << kind << " id " << it.id << " is used twice";
      Fail(os);
    }
  return out;
}

template <typename T>
const T& Lookup(const std::unordered_map<int, const T*>& map, int id, const char* elem_kind,
                int elem_id, const char* what) {
  auto it = map.find(id);
  if (it == map.end()) {
    std::ostringstream os;
    os << elem_kind << " " << elem_id << ": " << what << " " << id << " is not defined";
    Fail(os);
  }
  return *it->second;
}

void RequirePositive(const char* kind, int id, const char* name, double v) {
  if (v > 0.0) return;
  std::ostringstream os;
  os << kind << " " << id << ": " << name << " must be > 0, got " << v;
  Fail(os);
}

class Assembler {
 public:
  explicit Assembler(AssembledStructure& s) : s_(s) {}

  // add a dense element matrix over full DOFs `dofs` to K or M.
  template <typename Mat>
  void Add(Triplets& t, const Mat& a, const std::vector<int>& dofs) {
    for (int r = 0; r < static_cast<int>(dofs.size()); ++r) {
      const int er = s_.equation[dofs[r]];
      if (er < 0) continue;
      for (int c = 0; c < static_cast<int>(dofs.size()); ++c) {
        const int ec = s_.equation[dofs[c]];
        if (ec >= 0 && a(r, c) != 0.0) t.emplace_back(er, ec, a(r, c));
      }
    }
  }

 private:
  AssembledStructure& s_;
};

}  // namespace

int AssembledStructure::Equation(int node_id, int dof) const {
  auto it = node_index.find(node_id);
  if (it == node_index.end()) {
    std::ostringstream os;
    os << "node " << node_id << " is not defined";
    Fail(os);
  }
  RQ_VERIFY(dof >= 0 && dof < kDofsPerNode, "dof " << dof << " is not in 0..5");
  return equation[kDofsPerNode * it->second + dof];
}

std::string AssembledStructure::DofLabel(int eq) const {
  RQ_VERIFY(eq >= 0 && eq < size(), "equation " << eq << " is not in 0.." << size() - 1);
  const int full = full_dof[eq];
  std::ostringstream os;
  os << "node " << node_ids[full / kDofsPerNode] << " " << DofName(full % kDofsPerNode);
  return os.str();
}

Matrix AssembledStructure::TranslationInfluence() const {
  Matrix r = Matrix::Zero(size(), 3);
  for (int eq = 0; eq < size(); ++eq) {
    const int d = full_dof[eq] % kDofsPerNode;
    if (d < 3) r(eq, d) = 1.0;
  }
  return r;
}

AssembledStructure Assemble(const Model& model) {
  AssembledStructure s;
  const int n_nodes = static_cast<int>(model.nodes.size());
  for (int i = 0; i < n_nodes; ++i) {
    s.node_ids.push_back(model.nodes[i].id);
    if (!s.node_index.emplace(model.nodes[i].id, i).second) {
      std::ostringstream os;
      os << "node id " << model.nodes[i].id << " is used twice";
      Fail(os);
    }
  }
  const auto node_of = [&](const char* kind, int elem_id, int node_id) {
    auto it = s.node_index.find(node_id);
    if (it == s.node_index.end()) {
      std::ostringstream os;
      os << kind << " " << elem_id << ": node " << node_id << " is not defined";
      Fail(os);
    }
    return it->second;
  };
  const auto materials = IndexById(model.materials, "material");
  const auto sections = IndexById(model.sections, "section");

  // free-DOF numbering
  std::vector<bool> fixed(kDofsPerNode * n_nodes, false);
  for (const Support& sup : model.supports) {
    const int i = node_of("support at", sup.node, sup.node);
    for (int d = 0; d < kDofsPerNode; ++d)
      if (sup.fixed[d]) fixed[kDofsPerNode * i + d] = true;
  }
  s.equation.assign(kDofsPerNode * n_nodes, -1);
  for (int f = 0; f < kDofsPerNode * n_nodes; ++f)
    if (!fixed[f]) {
      s.equation[f] = s.size();
      s.full_dof.push_back(f);
    }

  Assembler as(s);
  Triplets kt, mt, ct;
  const auto dofs_of = [](int i, int j, int per_node) {
    std::vector<int> d;
    for (int n : {i, j})
      for (int k = 0; k < per_node; ++k) d.push_back(kDofsPerNode * n + k);
    return d;
  };

  for (const Truss& e : model.trusses) {
    const int i = node_of("truss", e.id, e.node_i), j = node_of("truss", e.id, e.node_j);
    const Material& mat = Lookup(materials, e.material, "truss", e.id, "material");
    const Section& sec = Lookup(sections, e.section, "truss", e.id, "section");
    RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
    RequirePositive("section", sec.id, "area_m2", sec.area_m2);
    double l = 0.0;
    const Eigen::Vector3d c = TrussAxis(e.id, model.nodes[i].x_m, model.nodes[j].x_m, l);
    const std::vector<int> d = dofs_of(i, j, 3);
    as.Add(kt, TrussStiffness(c, l, mat.youngs_modulus_Pa, sec.area_m2), d);
    as.Add(mt, TrussMass(l, mat.density_kg_per_m3, sec.area_m2, model.mass_kind), d);
  }

  for (const Beam& e : model.beams) {
    const int i = node_of("beam", e.id, e.node_i), j = node_of("beam", e.id, e.node_j);
    const Material& mat = Lookup(materials, e.material, "beam", e.id, "material");
    const Section& sec = Lookup(sections, e.section, "beam", e.id, "section");
    RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
    RequirePositive("section", sec.id, "area_m2", sec.area_m2);
    RequirePositive("section", sec.id, "iy_m4", sec.iy_m4);
    RequirePositive("section", sec.id, "iz_m4", sec.iz_m4);
    RequirePositive("section", sec.id, "j_m4", sec.j_m4);
    const Eigen::Vector3d& xi = model.nodes[i].x_m;
    const Eigen::Vector3d& xj = model.nodes[j].x_m;
    const Eigen::Matrix3d axes = BeamAxes(e.id, xi, xj, e.reference);
    BeamProperties p{(xj - xi).norm(), mat.youngs_modulus_Pa, ShearModulus(mat),
                     mat.density_kg_per_m3, sec};
    const std::vector<int> d = dofs_of(i, j, kDofsPerNode);
    as.Add(kt, BeamToGlobal(BeamLocalStiffness(p), axes), d);
    as.Add(mt, BeamToGlobal(BeamLocalMass(p, model.mass_kind), axes), d);
  }

  for (const PointMass& pm : model.point_masses) {
    const int i = node_of("point mass", pm.id, pm.node);
    Eigen::Matrix<double, 6, 1> diag;
    diag << pm.mass_kg, pm.mass_kg, pm.mass_kg, pm.rotary_inertia_kg_m2;
    for (int d = 0; d < kDofsPerNode; ++d) {
      const int eq = s.equation[kDofsPerNode * i + d];
      if (eq >= 0 && diag[d] != 0.0) mt.emplace_back(eq, eq, diag[d]);
    }
  }

  for (const GroundSpring& g : model.springs) {
    const int i = node_of("spring", g.id, g.node);
    if (g.dof < 0 || g.dof >= kDofsPerNode) {
      std::ostringstream os;
      os << "spring " << g.id << ": dof " << g.dof << " is not in 0..5 (ux..rz)";
      Fail(os);
    }
    const int eq = s.equation[kDofsPerNode * i + g.dof];
    if (eq < 0) continue;  // on a fixed DOF it carries no force
    if (g.stiffness_N_per_m != 0.0) kt.emplace_back(eq, eq, g.stiffness_N_per_m);
    if (g.damping_N_s_per_m != 0.0) ct.emplace_back(eq, eq, g.damping_N_s_per_m);
  }

  const int n = s.size();
  s.stiffness.resize(n, n);
  s.mass.resize(n, n);
  s.damping.resize(n, n);
  s.stiffness.setFromTriplets(kt.begin(), kt.end());
  s.mass.setFromTriplets(mt.begin(), mt.end());
  s.damping.setFromTriplets(ct.begin(), ct.end());
  return s;
}

}  // namespace rq::structure
