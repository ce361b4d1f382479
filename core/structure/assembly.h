// core/structure/assembly.h: a Model → sparse K, M (and the ground dashpots' C) on the
// free DOFs.
//
//   K = sum_e A_e^T K_e A_e,  M = sum_e A_e^T M_e A_e  (+ springs, point masses),
// where A_e picks the element's DOFs out of the free ones; fixed DOFs are eliminated
// (their rows and columns dropped), which imposes u = 0 there exactly.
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
  SparseMatrix damping;    // C of the ground dashpots only (n_free x n_free)
  std::vector<int> node_ids;   // (n_nodes) node index → node id, in model order
  std::vector<int> equation;   // (6 n_nodes) full DOF 6 index + dof → free equation or -1
  std::vector<int> full_dof;   // (n_free) free equation → full DOF
  std::unordered_map<int, int> node_index;  // node id → node index

  int size() const { return static_cast<int>(full_dof.size()); }
  // free equation of (node id, dof), -1 when the DOF is fixed; throws InputError for an
  // unknown node.
  int Equation(int node_id, int dof) const;
  // "node 12 uy" for free equation eq.
  std::string DofLabel(int eq) const;
  // r (n_free x 3): column d is 1 at every free translational DOF along global d
  // (a unit rigid translation), 0 elsewhere.
  Matrix TranslationInfluence() const;
};

// validates the model and assembles it; throws InputError naming the element, node,
// material or section at fault.
AssembledStructure Assemble(const Model& model);

}  // namespace rq::structure
