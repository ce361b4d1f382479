#include "core/structure/assembly.h"

#include <Eigen/Geometry>

#include <sstream>

#include "core/structure/beam_element.h"
#include "core/structure/line_foundation.h"
#include "core/structure/shell_element.h"
#include "core/structure/solid_element.h"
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

// add a dense element matrix over full DOFs `dofs` as triplets.
template <typename Mat>
void AddFull(Triplets& t, const Mat& a, const std::vector<int>& dofs) {
  for (int r = 0; r < static_cast<int>(dofs.size()); ++r)
    for (int c = 0; c < static_cast<int>(dofs.size()); ++c)
      if (a(r, c) != 0.0) t.emplace_back(dofs[r], dofs[c], a(r, c));
}

template <std::size_t N>
std::vector<int> DofsOf(const std::array<int, N>& node_indices, int per_node) {
  std::vector<int> d;
  for (int n : node_indices)
    for (int k = 0; k < per_node; ++k) d.push_back(kDofsPerNode * n + k);
  return d;
}

}  // namespace

void CheckNodeSpring(const NodeSpring& g, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj) {
  if (g.node_i == g.node_j) {
    std::ostringstream os;
    os << "node spring " << g.id << ": both ends are node " << g.node_i;
    Fail(os);
  }
  if (g.dof < 3) {
    Eigen::Vector3d off = xj - xi;
    off[g.dof] = 0.0;
    const double scale = std::max(1.0, xi.norm());
    if (off.norm() > 1e-9 * scale) {
      std::ostringstream os;
      os << "node spring " << g.id << ": nodes " << g.node_i << " and " << g.node_j << " are "
         << off.norm() << " m apart across its " << DofName(g.dof)
         << " axis; join coincident nodes (reach an offset point with a rigid link)";
      Fail(os);
    }
  }
}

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

Eigen::SparseVector<double> AssembledStructure::DisplacementMap(int node_id, int dof) const {
  auto it = node_index.find(node_id);
  if (it == node_index.end()) {
    std::ostringstream os;
    os << "node " << node_id << " is not defined";
    Fail(os);
  }
  RQ_VERIFY(dof >= 0 && dof < kDofsPerNode, "dof " << dof << " is not in 0..5");
  // T is column major: a row is gathered from the columns
  const int row = kDofsPerNode * it->second + dof;
  Eigen::SparseVector<double> out(size());
  const SparseMatrix t_row = full_to_free.row(row);
  for (int c = 0; c < t_row.outerSize(); ++c)
    for (SparseMatrix::InnerIterator e(t_row, c); e; ++e) out.coeffRef(c) = e.value();
  return out;
}

namespace {

// node ids -> indices in model order (s.node_ids, s.node_index); refuses a node id used
// twice and a group on an unknown node.
void IndexNodes(const Model& model, AssembledStructure& s) {
  for (int i = 0; i < static_cast<int>(model.nodes.size()); ++i) {
    s.node_ids.push_back(model.nodes[i].id);
    if (!s.node_index.emplace(model.nodes[i].id, i).second) {
      std::ostringstream os;
      os << "node id " << model.nodes[i].id << " is used twice";
      Fail(os);
    }
  }
  for (const NodeGroup& g : model.groups)
    for (int id : g.nodes)
      if (!s.node_index.count(id)) {
        std::ostringstream os;
        os << "group \"" << g.name << "\": node " << id << " is not defined";
        Fail(os);
      }
}

// the index of node `node_id` of element `elem_id` of kind `kind`.
int NodeIndex(const std::unordered_map<int, int>& node_index, const char* kind, int elem_id,
              int node_id) {
  auto it = node_index.find(node_id);
  if (it == node_index.end()) {
    std::ostringstream os;
    os << kind << " " << elem_id << ": node " << node_id << " is not defined";
    Fail(os);
  }
  return it->second;
}

void CheckDof(const char* kind, int id, int dof) {
  if (dof >= 0 && dof < kDofsPerNode) return;
  std::ostringstream os;
  os << kind << " " << id << ": dof " << dof << " is not in 0..5 (ux..rz)";
  Fail(os);
}

// K, M and C over the full DOFs (6 per node, model order) as triplets, element by element.
class FullMatrices {
 public:
  FullMatrices(const Model& model, const std::unordered_map<int, int>& node_index)
      : model_(model),
        node_index_(node_index),
        materials_(IndexById(model.materials, "material")),
        sections_(IndexById(model.sections, "section")) {}

  void AddTrusses();
  void AddBeams();
  void AddRailLines();
  void AddShells();
  void AddSolids();
  void AddPointMasses();
  void AddGroundSprings();
  void AddNodeSprings();
  void AddLineFoundations();
  // K, M, C (n_full x n_full).
  void Build(int n_full, SparseMatrix& k, SparseMatrix& m, SparseMatrix& c) const;

 private:
  int NodeOf(const char* kind, int elem_id, int node_id) const {
    return NodeIndex(node_index_, kind, elem_id, node_id);
  }
  void AddBeam(int id, int i, int j, const Material& mat, const Section& sec,
               const Eigen::Vector3d& reference);

  const Model& model_;
  const std::unordered_map<int, int>& node_index_;
  const std::unordered_map<int, const Material*> materials_;
  const std::unordered_map<int, const Section*> sections_;
  Triplets kt_, mt_, ct_;
};

void FullMatrices::AddBeam(int id, int i, int j, const Material& mat, const Section& sec,
                           const Eigen::Vector3d& reference) {
  RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
  RequirePositive("section", sec.id, "area_m2", sec.area_m2);
  RequirePositive("section", sec.id, "iy_m4", sec.iy_m4);
  RequirePositive("section", sec.id, "iz_m4", sec.iz_m4);
  RequirePositive("section", sec.id, "j_m4", sec.j_m4);
  const Eigen::Vector3d& xi = model_.nodes[i].x_m;
  const Eigen::Vector3d& xj = model_.nodes[j].x_m;
  const Eigen::Matrix3d axes = BeamAxes(id, xi, xj, reference);
  BeamProperties p{(xj - xi).norm(), mat.youngs_modulus_Pa, ShearModulus(mat),
                   mat.density_kg_per_m3, sec};
  const std::vector<int> d = DofsOf(std::array<int, 2>{i, j}, kDofsPerNode);
  AddFull(kt_, BeamToGlobal(BeamLocalStiffness(p), axes), d);
  AddFull(mt_, BeamToGlobal(BeamLocalMass(p, model_.mass_kind), axes), d);
}

void FullMatrices::AddTrusses() {
  for (const Truss& e : model_.trusses) {
    const int i = NodeOf("truss", e.id, e.node_i), j = NodeOf("truss", e.id, e.node_j);
    const Material& mat = Lookup(materials_, e.material, "truss", e.id, "material");
    const Section& sec = Lookup(sections_, e.section, "truss", e.id, "section");
    RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
    RequirePositive("section", sec.id, "area_m2", sec.area_m2);
    double l = 0.0;
    const Eigen::Vector3d c = TrussAxis(e.id, model_.nodes[i].x_m, model_.nodes[j].x_m, l);
    const std::vector<int> d = DofsOf(std::array<int, 2>{i, j}, 3);
    AddFull(kt_, TrussStiffness(c, l, mat.youngs_modulus_Pa, sec.area_m2), d);
    AddFull(mt_, TrussMass(l, mat.density_kg_per_m3, sec.area_m2, model_.mass_kind), d);
  }
}

void FullMatrices::AddBeams() {
  for (const Beam& e : model_.beams) {
    const int i = NodeOf("beam", e.id, e.node_i), j = NodeOf("beam", e.id, e.node_j);
    AddBeam(e.id, i, j, Lookup(materials_, e.material, "beam", e.id, "material"),
            Lookup(sections_, e.section, "beam", e.id, "section"), e.reference);
  }
}

void FullMatrices::AddRailLines() {
  for (const RailLine& r : model_.rail_lines) {
    if (r.nodes.size() < 2) {
      std::ostringstream os;
      os << "rail line " << r.id << " (" << r.name << "): needs at least 2 nodes, got "
         << r.nodes.size();
      Fail(os);
    }
    const Material& mat = Lookup(materials_, r.material, "rail line", r.id, "material");
    const Section& sec = Lookup(sections_, r.section, "rail line", r.id, "section");
    for (std::size_t k = 0; k + 1 < r.nodes.size(); ++k) {
      const int i = NodeOf("rail line", r.id, r.nodes[k]);
      const int j = NodeOf("rail line", r.id, r.nodes[k + 1]);
      const Eigen::Vector3d x = model_.nodes[j].x_m - model_.nodes[i].x_m;
      // local z = the part of `up` normal to x: reference = up x x lies in local x-y
      const Eigen::Vector3d reference = r.up.cross(x);
      try {
        AddBeam(r.id, i, j, mat, sec, reference);
      } catch (const InputError& e) {
        std::ostringstream os;
        os << "rail line " << r.id << " (" << r.name << "), element " << k << " (nodes "
           << r.nodes[k] << ", " << r.nodes[k + 1] << "): " << e.what();
        Fail(os);
      }
    }
  }
}

void FullMatrices::AddShells() {
  for (const Shell& e : model_.shells) {
    std::array<Eigen::Vector3d, 4> x;
    std::array<int, 4> idx{};
    for (int k = 0; k < 4; ++k) {
      idx[k] = NodeOf("shell", e.id, e.nodes[k]);
      x[k] = model_.nodes[idx[k]].x_m;
    }
    const Material& mat = Lookup(materials_, e.material, "shell", e.id, "material");
    RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
    RequirePositive("shell", e.id, "thickness_m", e.thickness_m);
    const ShellProperties p{mat.youngs_modulus_Pa, PoissonRatio(mat, "shell", e.id),
                            mat.density_kg_per_m3, e.thickness_m};
    const ElementMatrices24 em = ShellMatrices(e.id, x, p, model_.mass_kind);
    const std::vector<int> d = DofsOf(idx, kDofsPerNode);
    AddFull(kt_, em.stiffness, d);
    AddFull(mt_, em.mass, d);
  }
}

void FullMatrices::AddSolids() {
  for (const Solid& e : model_.solids) {
    std::array<Eigen::Vector3d, 8> x;
    std::array<int, 8> idx{};
    for (int k = 0; k < 8; ++k) {
      idx[k] = NodeOf("solid", e.id, e.nodes[k]);
      x[k] = model_.nodes[idx[k]].x_m;
    }
    const Material& mat = Lookup(materials_, e.material, "solid", e.id, "material");
    RequirePositive("material", mat.id, "youngs_modulus_Pa", mat.youngs_modulus_Pa);
    const SolidProperties p{mat.youngs_modulus_Pa, PoissonRatio(mat, "solid", e.id),
                            mat.density_kg_per_m3};
    const ElementMatrices24 em = SolidMatrices(e.id, x, p, model_.mass_kind);
    const std::vector<int> d = DofsOf(idx, 3);
    AddFull(kt_, em.stiffness, d);
    AddFull(mt_, em.mass, d);
  }
}

void FullMatrices::AddPointMasses() {
  for (const PointMass& pm : model_.point_masses) {
    const int i = NodeOf("point mass", pm.id, pm.node);
    Eigen::Matrix<double, 6, 1> diag;
    diag << pm.mass_kg, pm.mass_kg, pm.mass_kg, pm.rotary_inertia_kg_m2;
    for (int d = 0; d < kDofsPerNode; ++d)
      if (diag[d] != 0.0) mt_.emplace_back(kDofsPerNode * i + d, kDofsPerNode * i + d, diag[d]);
  }
}

void FullMatrices::AddGroundSprings() {
  for (const GroundSpring& g : model_.springs) {
    const int i = NodeOf("spring", g.id, g.node);
    CheckDof("spring", g.id, g.dof);
    const int f = kDofsPerNode * i + g.dof;
    if (g.stiffness_N_per_m != 0.0) kt_.emplace_back(f, f, g.stiffness_N_per_m);
    if (g.damping_N_s_per_m != 0.0) ct_.emplace_back(f, f, g.damping_N_s_per_m);
  }
}

void FullMatrices::AddNodeSprings() {
  for (const NodeSpring& g : model_.node_springs) {
    const int i = NodeOf("node spring", g.id, g.node_i);
    const int j = NodeOf("node spring", g.id, g.node_j);
    CheckDof("node spring", g.id, g.dof);
    CheckNodeSpring(g, model_.nodes[i].x_m, model_.nodes[j].x_m);
    const std::vector<int> d = {kDofsPerNode * i + g.dof, kDofsPerNode * j + g.dof};
    Eigen::Matrix2d unit;
    unit << 1, -1, -1, 1;
    AddFull(kt_, g.stiffness_N_per_m * unit, d);
    AddFull(ct_, g.damping_N_s_per_m * unit, d);
  }
}

void FullMatrices::AddLineFoundations() {
  for (int l = 0; l < static_cast<int>(model_.rail_lines.size()); ++l)
    if (model_.rail_lines[l].foundation) AddLineFoundation(model_, l, node_index_, kt_, ct_);
}

void FullMatrices::Build(int n_full, SparseMatrix& k, SparseMatrix& m, SparseMatrix& c) const {
  k.resize(n_full, n_full);
  m.resize(n_full, n_full);
  c.resize(n_full, n_full);
  k.setFromTriplets(kt_.begin(), kt_.end());
  m.setFromTriplets(mt_.begin(), mt_.end());
  c.setFromTriplets(ct_.begin(), ct_.end());
}

// the node index of every node's rigid-link master (-1: not a slave) and the fixed full
// DOFs; refuses a link to itself, a node slave of two links, a chain, a supported slave.
void ConstrainedDofs(const Model& model, const AssembledStructure& s, std::vector<int>& master_of,
                     std::vector<bool>& fixed) {
  const int n_nodes = static_cast<int>(model.nodes.size());
  const auto node_of = [&](const char* kind, int elem_id, int node_id) {
    return NodeIndex(s.node_index, kind, elem_id, node_id);
  };
  fixed.assign(kDofsPerNode * n_nodes, false);
  for (const Support& sup : model.supports) {
    const int i = node_of("support at", sup.node, sup.node);
    for (int d = 0; d < kDofsPerNode; ++d)
      if (sup.fixed[d]) fixed[kDofsPerNode * i + d] = true;
  }
  master_of.assign(n_nodes, -1);  // node index → master node index
  for (const RigidLink& r : model.rigid_links) {
    const int m = node_of("rigid link", r.id, r.master), sl = node_of("rigid link", r.id, r.slave);
    std::ostringstream os;
    if (m == sl) os << "rigid link " << r.id << ": node " << r.slave << " is linked to itself";
    else if (master_of[sl] >= 0) os << "rigid link " << r.id << ": node " << r.slave
                                    << " is already the slave of another link";
    if (!os.str().empty()) Fail(os);
    master_of[sl] = m;
  }
  for (const RigidLink& r : model.rigid_links)
    if (master_of[s.node_index.at(r.master)] >= 0) {
      std::ostringstream os;
      os << "rigid link " << r.id << ": master node " << r.master
         << " is itself a slave (chains are not supported: link to the chain's first master)";
      Fail(os);
    }
  for (int i = 0; i < n_nodes; ++i)
    if (master_of[i] >= 0)
      for (int d = 0; d < kDofsPerNode; ++d)
        if (fixed[kDofsPerNode * i + d]) {
          std::ostringstream os;
          os << "node " << model.nodes[i].id << " is a rigid-link slave and has a support on "
             << DofName(d) << ": support its master instead";
          Fail(os);
        }
}

// T0 (n_full x n_candidates): u_full = T0 q over the candidate unknowns, every full DOF
// neither fixed nor a slave (candidate_dof: their full DOFs); a slave's rows follow its
// master, u_s = u_m + theta_m x r.
SparseMatrix CandidateMap(const Model& model, const std::vector<int>& master_of,
                          const std::vector<bool>& fixed, std::vector<int>& candidate_dof) {
  const int n_full = static_cast<int>(fixed.size());
  std::vector<int> candidate(n_full, -1);
  candidate_dof.clear();
  for (int f = 0; f < n_full; ++f)
    if (!fixed[f] && master_of[f / kDofsPerNode] < 0) {
      candidate[f] = static_cast<int>(candidate_dof.size());
      candidate_dof.push_back(f);
    }
  Triplets tt;
  for (int f = 0; f < n_full; ++f) {
    const int node = f / kDofsPerNode, d = f % kDofsPerNode;
    if (candidate[f] >= 0) {
      tt.emplace_back(f, candidate[f], 1.0);
      continue;
    }
    if (master_of[node] < 0) continue;  // fixed
    const int m = master_of[node];
    const auto add = [&](int md, double a) {
      const int c = candidate[kDofsPerNode * m + md];
      if (c >= 0 && a != 0.0) tt.emplace_back(f, c, a);
    };
    add(d, 1.0);
    if (d < 3) {
      // u_s = u_m + theta_m x r: (theta x r)_d = sum over e of eps(d, e, g) theta_e r_g
      const Eigen::Vector3d r = model.nodes[node].x_m - model.nodes[m].x_m;
      const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
      add(3 + e1, r[e2]);
      add(3 + e2, -r[e1]);
    }
  }
  SparseMatrix t0(n_full, static_cast<int>(candidate_dof.size()));
  t0.setFromTriplets(tt.begin(), tt.end());
  return t0;
}

}  // namespace

AssembledStructure Assemble(const Model& model) {
  AssembledStructure s;
  const int n_full = kDofsPerNode * static_cast<int>(model.nodes.size());
  IndexNodes(model, s);

  // --- element matrices over the full DOFs ---------------------------------------------
  SparseMatrix k_full, m_full, c_full;
  {
    FullMatrices full(model, s.node_index);
    full.AddTrusses();
    full.AddBeams();
    full.AddRailLines();
    full.AddShells();
    full.AddSolids();
    full.AddPointMasses();
    full.AddGroundSprings();
    full.AddNodeSprings();
    full.AddLineFoundations();
    full.Build(n_full, k_full, m_full, c_full);
  }

  // --- the constraint map T ------------------------------------------------------------
  std::vector<int> master_of;
  std::vector<bool> fixed;
  ConstrainedDofs(model, s, master_of, fixed);
  std::vector<int> candidate_dof;
  const SparseMatrix t0 = CandidateMap(model, master_of, fixed, candidate_dof);
  const int n_cand = static_cast<int>(candidate_dof.size());
  const SparseMatrix k0 = SparseMatrix(t0.transpose()) * k_full * t0;
  const SparseMatrix m0 = SparseMatrix(t0.transpose()) * m_full * t0;

  // drop the candidates nothing touches (zero row and column in K and M)
  const Vector kd = k0.diagonal(), md = m0.diagonal();
  Triplets st;
  s.equation.assign(n_full, -1);
  for (int c = 0; c < n_cand; ++c)
    if (kd[c] != 0.0 || md[c] != 0.0) {
      s.equation[candidate_dof[c]] = s.size();
      st.emplace_back(c, s.size(), 1.0);
      s.full_dof.push_back(candidate_dof[c]);
    }
  const int n = s.size();
  SparseMatrix select(n_cand, n);
  select.setFromTriplets(st.begin(), st.end());
  const SparseMatrix select_t = select.transpose();
  s.full_to_free = t0 * select;
  const SparseMatrix t_t = s.full_to_free.transpose();
  s.stiffness = select_t * k0 * select;
  s.mass = select_t * m0 * select;
  s.damping = t_t * c_full * s.full_to_free;
  s.stiffness.prune(0.0);
  s.mass.prune(0.0);
  s.damping.prune(0.0);
  return s;
}

}  // namespace rq::structure
