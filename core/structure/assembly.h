// core/structure/assembly.h: a Model → sparse K, M (and the dashpots' C) on the free DOFs.
//
// every element is first assembled over the full DOFs (6 per node):
//   K_full = sum_e A_e^T K_e A_e,  M_full = sum_e A_e^T M_e A_e  (+ springs, point masses),
// then reduced to the free DOFs q by the constraint map u_full = T q:
//   K = T^T K_full T,   M = T^T M_full T,   C = T^T C_full T.
// T drops fixed DOFs (u = 0 exactly), expresses each rigid-link slave through its master
// (u_s = u_m + theta_m x r, theta_s = theta_m) and drops the DOFs nothing touches.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "core/structure/model.h"
#include "core/types.h"

namespace rq::structure {

struct AssembledStructure {
  SparseMatrix stiffness;  // K (n_free x n_free)
  SparseMatrix mass;       // M (n_free x n_free)
  SparseMatrix damping;    // C of the dashpots and foundations only (n_free x n_free)
  SparseMatrix full_to_free;  // T (6 n_nodes x n_free): u_full = T q
  std::vector<int> node_ids;   // (n_nodes) node index → node id, in model order
  // (6 n_nodes) full DOF 6 index + dof → free equation, or -1 for a DOF that is fixed,
  // a rigid-link slave or untouched
  std::vector<int> equation;
  std::vector<int> full_dof;   // (n_free) free equation → full DOF
  std::unordered_map<int, int> node_index;  // node id → node index

  int size() const { return static_cast<int>(full_dof.size()); }
  // free equation of (node id, dof), -1 when the DOF is fixed; throws InputError for an
  // unknown node.
  int Equation(int node_id, int dof) const;
  // the row of T for (node id, dof): u(node, dof) = row . q (n_free); works for slaves
  // and fixed DOFs (a zero row) alike. throws InputError for an unknown node.
  Eigen::SparseVector<double> DisplacementMap(int node_id, int dof) const;
  // "node 12 uy" for free equation eq.
  std::string DofLabel(int eq) const;
  // r (n_free x 3): column d is 1 at every free translational DOF along global d
  // (a unit rigid translation), 0 elsewhere.
  Matrix TranslationInfluence() const;
};

// validates the model and assembles it; throws InputError naming the element, node,
// material or section at fault.
AssembledStructure Assemble(const Model& model);

// refuses (InputError naming the spring) a node spring whose ends are one node, or whose
// nodes at xi and xj are apart across its (translational) axis.
void CheckNodeSpring(const NodeSpring& g, const Eigen::Vector3d& xi, const Eigen::Vector3d& xj);

}  // namespace rq::structure
