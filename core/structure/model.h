// core/structure/model.h: the description of a structure (nodes, materials, sections,
// elements, springs, links, supports). a plain description: Assemble() validates it and turns it
// into sparse K, M (assembly.h); nothing here changes during a run.
//
// every node carries 6 DOFs in global axes, in the order ux, uy, uz, rx, ry, rz (m, rad).
// a DOF that no element, spring or mass touches (the rotations of a node only trusses or
// solids reach) is dropped from the equations like a fixed one.
// ids are the user's (any int, unique per kind); errors name them.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rq::structure {

enum Dof : int { kUx = 0, kUy = 1, kUz = 2, kRx = 3, kRy = 4, kRz = 5 };
inline constexpr int kDofsPerNode = 6;
// the one table of a node's DOF names, in DOF order (messages, JSON keys, CSV columns).
inline constexpr std::array<const char*, kDofsPerNode> kDofNames = {"ux", "uy", "uz",
                                                                   "rx", "ry", "rz"};
// kDofNames[dof], "?" outside 0..5.
const char* DofName(int dof);
// the DOF named `name` in kDofNames, -1 if none.
int DofIndex(const std::string& name);
// kDofNames as strings (a JSON reader's list of choices).
std::vector<std::string> DofNameList();

struct Node {
  int id = 0;
  Eigen::Vector3d x_m = Eigen::Vector3d::Zero();  // position (3), m
};

struct Material {
  int id = 0;
  double youngs_modulus_Pa = 0.0;
  std::optional<double> shear_modulus_Pa;  // G; when absent, G = E / (2 (1 + nu))
  std::optional<double> poisson_ratio;     // nu
  double density_kg_per_m3 = 0.0;
};

struct Section {
  int id = 0;
  double area_m2 = 0.0;
  double iy_m4 = 0.0;  // second moment about local y (bending in the local x-z plane)
  double iz_m4 = 0.0;  // second moment about local z (bending in the local x-y plane)
  double j_m4 = 0.0;   // torsion constant
  // shear areas kappa A for Timoshenko bending in the local x-y (ay) and x-z (az)
  // planes; 0 means rigid in shear (Euler-Bernoulli).
  double shear_area_y_m2 = 0.0;
  double shear_area_z_m2 = 0.0;
};

// 2-node axial bar.
struct Truss {
  int id = 0;
  int node_i = 0, node_j = 0;
  int material = 0, section = 0;
};

// 2-node 3D frame beam. local x runs from node_i to node_j; the reference vector (3,
// global) lies in the local x-y plane: z = x × ref / |x × ref|, y = z × x.
struct Beam {
  int id = 0;
  int node_i = 0, node_j = 0;
  int material = 0, section = 0;
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
};

// mass (kg) on ux, uy, uz and rotary inertia (3, kg m^2, about global x, y, z) on rx, ry, rz.
struct PointMass {
  int id = 0;
  int node = 0;
  double mass_kg = 0.0;
  Eigen::Vector3d rotary_inertia_kg_m2 = Eigen::Vector3d::Zero();
};

// linear spring and dashpot between one DOF of a node and the ground. for rotational
// DOFs the units are N m/rad and N m s/rad.
struct GroundSpring {
  int id = 0;
  int node = 0;
  int dof = kUx;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
};

// linear spring and dashpot between the same DOF of two nodes, on the relative
// displacement d = q(node_j, dof) - q(node_i, dof) (global axes). a translational spring
// must join coincident nodes or nodes offset along its own axis (else its force pair
// makes a couple and the spring resists rigid rotation): reach an offset point with a
// rigid link.
struct NodeSpring {
  int id = 0;
  int node_i = 0, node_j = 0;
  int dof = kUx;
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
};

// 4-node flat shell: membrane with drilling stiffness + Mindlin plate bending with
// assumed transverse shear (MITC4), shell_element.h. nodes go counter-clockwise around
// the element normal n = (x2 - x0) x (x3 - x1) and must lie in one plane.
struct Shell {
  int id = 0;
  std::array<int, 4> nodes{};
  int material = 0;
  double thickness_m = 0.0;
};

// 8-node hexahedron (translations only), solid_element.h. nodes 0-3 go round one face,
// 4-7 round the opposite face with node 4 opposite node 0, numbered so that the
// Jacobian is positive (0-1-2-3 counter-clockwise seen from the side of 4-7).
struct Solid {
  int id = 0;
  std::array<int, 8> nodes{};
  int material = 0;
};

// the slave node moves with the master as one rigid body (small rotations):
//   u_s = u_m + theta_m x (x_s - x_m),   theta_s = theta_m.
// a slave is eliminated from the equations; its displacement stays available through
// AssembledStructure::full_to_free. a master may not itself be a slave.
struct RigidLink {
  int id = 0;
  int master = 0;
  int slave = 0;
};

// elastic support per unit length under a whole rail/track line, acting on the
// cross-section motion (lateral = local y, vertical = local z, roll = about local x) of
// the line relative to the ground (to_line absent) or to the same-station cross-section
// of another line with as many nodes (rail on a track). line_foundation.h.
struct LineFoundation {
  double lateral_N_per_m2 = 0.0, vertical_N_per_m2 = 0.0;  // N/m per m of line
  double roll_N_per_rad = 0.0;                              // N m/rad per m of line
  double lateral_N_s_per_m2 = 0.0, vertical_N_s_per_m2 = 0.0, roll_N_s_per_rad = 0.0;
  std::optional<int> to_line;
};

// rail and track elements (seed §4.1, Fig. 5): a long member along `nodes` (in order)
// whose cross-section moves as a rigid body in its own plane (lateral, vertical, roll)
// while its motion along the member is a beam (one Beam element per node pair, with
// the line's material and section). `up` (global) fixes the cross-section axes: local
// x along the line, local z = the part of `up` normal to x, local y = z x x. the
// cross-section displacement anywhere along the line, and its map onto the DOFs, is
// rail_line.h. name: "rail", "track", or any label for messages and outputs.
struct RailLine {
  int id = 0;
  std::string name;
  std::vector<int> nodes;
  int material = 0, section = 0;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::optional<LineFoundation> foundation;
};

// a nonlinear spring on one DOF, node to ground (node_j absent: d = q(node_i, dof)) or
// between two nodes (d = q(node_j, dof) - q(node_i, dof)); its force enters f(q, q')
// of the system (nonlinear_springs.h), not K. laws:
//   bilinear:   elastic, F = k1 d for |d| <= F_y / k1, then slope k2 (symmetric);
//   gap:        F = k1 (d - gap) once d > gap (gap_direction +1) or
//               F = k1 (d + gap) once d < -gap (gap_direction -1), else 0;
//   hysteretic: bilinear with kinematic hardening (elastic k1, yield F_y, hardening k2),
//               history carried in the state.
// a dashpot c in parallel acts on d' (for the gap only while closed).
struct NonlinearSpring {
  enum class Law { kBilinear, kGap, kHysteretic };
  int id = 0;
  int node_i = 0;
  std::optional<int> node_j;
  int dof = kUx;
  Law law = Law::kBilinear;
  double stiffness_N_per_m = 0.0;             // k1
  double yield_force_N = 0.0;                 // F_y (bilinear, hysteretic)
  double post_yield_stiffness_N_per_m = 0.0;  // k2 (bilinear, hysteretic)
  double gap_m = 0.0;                         // gap >= 0
  int gap_direction = 1;                      // +1 or -1
  double damping_N_s_per_m = 0.0;
};

struct Support {
  int node = 0;
  std::array<bool, kDofsPerNode> fixed{};  // true = DOF held at zero
};

// a named set of nodes (pier bases, deck nodes, ...) that studies refer to.
struct NodeGroup {
  std::string name;
  std::vector<int> nodes;
};

enum class MassKind { kConsistent, kLumped };

struct Model {
  std::vector<Node> nodes;
  std::vector<Material> materials;
  std::vector<Section> sections;
  std::vector<Truss> trusses;
  std::vector<Beam> beams;
  std::vector<PointMass> point_masses;
  std::vector<GroundSpring> springs;
  std::vector<NodeSpring> node_springs;
  std::vector<Shell> shells;
  std::vector<Solid> solids;
  std::vector<RigidLink> rigid_links;
  std::vector<RailLine> rail_lines;
  std::vector<NonlinearSpring> nonlinear_springs;  // not in K: see nonlinear_springs.h
  std::vector<Support> supports;
  std::vector<NodeGroup> groups;
  MassKind mass_kind = MassKind::kConsistent;

  // convenience builders; they do not validate (Assemble does).
  void AddNode(int id, double x, double y, double z);
  void Fix(int node, std::initializer_list<int> dofs);
  void FixAll(int node);
  // the group called `name`; throws InputError listing the groups there are.
  const NodeGroup& Group(const std::string& name) const;
};

// shear modulus G of a material: given, or E / (2 (1 + nu)); throws InputError naming
// the material when neither is usable.
double ShearModulus(const Material& m);

// Poisson's ratio of a material used by element `kind` `id` (a shell, a solid): given, or
// E / 2G - 1; throws InputError naming both when it is outside (-1, 0.5).
double PoissonRatio(const Material& m, const char* kind, int id);

}  // namespace rq::structure
