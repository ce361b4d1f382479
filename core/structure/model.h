// core/structure/model.h: the description of a frame/truss structure (nodes, materials,
// sections, elements, supports). a plain description: Assemble() validates it and turns it
// into sparse K, M (assembly.h); nothing here changes during a run.
//
// every node carries 6 DOFs in global axes, in the order ux, uy, uz, rx, ry, rz (m, rad).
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
// "ux", "uy", ... for messages.
const char* DofName(int dof);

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

struct Support {
  int node = 0;
  std::array<bool, kDofsPerNode> fixed{};  // true = DOF held at zero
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
  std::vector<Support> supports;
  MassKind mass_kind = MassKind::kConsistent;

  // convenience builders; they do not validate (Assemble does).
  void AddNode(int id, double x, double y, double z);
  void Fix(int node, std::initializer_list<int> dofs);
  void FixAll(int node);
};

// shear modulus G of a material: given, or E / (2 (1 + nu)); throws InputError naming
// the material when neither is usable.
double ShearModulus(const Material& m);

}  // namespace rq::structure
