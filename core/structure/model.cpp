#include "core/structure/model.h"

#include <sstream>

#include "core/verify.h"

namespace rq::structure {

const char* DofName(int dof) { return (dof >= 0 && dof < kDofsPerNode) ? kDofNames[dof] : "?"; }

int DofIndex(const std::string& name) {
  for (int d = 0; d < kDofsPerNode; ++d)
    if (name == kDofNames[d]) return d;
  return -1;
}

std::vector<std::string> DofNameList() { return {kDofNames.begin(), kDofNames.end()}; }

void Model::AddNode(int id, double x, double y, double z) {
  nodes.push_back({id, Eigen::Vector3d(x, y, z)});
}

void Model::Fix(int node, std::initializer_list<int> dofs) {
  Support s{node, {}};
  for (int d : dofs) {
    if (d < 0 || d >= kDofsPerNode) {
      std::ostringstream os;
      os << "support at node " << node << ": dof " << d << " is not in 0..5";
      throw InputError(os.str());
    }
    s.fixed[d] = true;
  }
  supports.push_back(s);
}

void Model::FixAll(int node) { Fix(node, {kUx, kUy, kUz, kRx, kRy, kRz}); }

const NodeGroup& Model::Group(const std::string& name) const {
  for (const NodeGroup& g : groups)
    if (g.name == name) return g;
  std::ostringstream os;
  os << "no node group \"" << name << "\"; the model has";
  if (groups.empty()) os << " none";
  for (std::size_t i = 0; i < groups.size(); ++i) os << (i ? ", " : " ") << groups[i].name;
  throw InputError(os.str());
}

double ShearModulus(const Material& m) {
  std::ostringstream os;
  if (m.shear_modulus_Pa) {
    if (*m.shear_modulus_Pa > 0.0) return *m.shear_modulus_Pa;
    os << "material " << m.id << ": shear modulus must be > 0, got " << *m.shear_modulus_Pa;
    throw InputError(os.str());
  }
  if (m.poisson_ratio && *m.poisson_ratio > -1.0 && *m.poisson_ratio < 0.5)
    return m.youngs_modulus_Pa / (2.0 * (1.0 + *m.poisson_ratio));
  os << "material " << m.id << ": needs a shear modulus G > 0 or a Poisson ratio in (-1, 0.5)";
  if (m.poisson_ratio) os << ", got nu = " << *m.poisson_ratio;
  throw InputError(os.str());
}

double PoissonRatio(const Material& m, const char* kind, int id) {
  if (m.poisson_ratio) return *m.poisson_ratio;
  const double nu = m.youngs_modulus_Pa / (2.0 * ShearModulus(m)) - 1.0;
  if (!(nu > -1.0 && nu < 0.5)) {
    std::ostringstream os;
    os << kind << " " << id << ": material " << m.id << " gives nu = E / 2G - 1 = " << nu
       << ", outside (-1, 0.5)";
    throw InputError(os.str());
  }
  return nu;
}

}  // namespace rq::structure
