#include "studies/model_file.h"

#include <map>

#include "core/structure/sections.h"
#include "core/verify.h"
#include "studies/json_reader.h"

namespace rq {
namespace {

namespace st = structure;

const std::map<std::string, int>& DofNames() {
  static const std::map<std::string, int> names = {{"ux", st::kUx}, {"uy", st::kUy},
                                                   {"uz", st::kUz}, {"rx", st::kRx},
                                                   {"ry", st::kRy}, {"rz", st::kRz}};
  return names;
}

int Dof(JsonObject& o, const std::string& key) {
  const std::string name = o.Choice(key, {"ux", "uy", "uz", "rx", "ry", "rz"});
  return DofNames().at(name);
}

int Id(JsonObject& o, const std::string& key = "id") {
  const long long id = o.RequiredInteger(key);
  if (id < 0 || id > 2000000000) o.Fail(key, "an integer id from 0 to 2e9");
  return static_cast<int>(id);
}

Eigen::Vector3d Vec3(JsonObject& o, const std::string& key) {
  const auto v = o.NumberArray(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::pair<int, int> TwoNodes(JsonObject& o) {
  const auto v = o.NumberArray("nodes", 2);
  for (double x : v)
    if (x != static_cast<int>(x) || x < 0) o.Fail("nodes", "two node ids");
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

// the fields every two-node element has: id, nodes, material, section
template <class Element>
Element TwoNodeElement(JsonObject& o) {
  Element e;
  e.id = Id(o);
  std::tie(e.node_i, e.node_j) = TwoNodes(o);
  e.material = Id(o, "material");
  e.section = Id(o, "section");
  return e;
}

st::Section ReadSection(JsonObject& o) {
  const int id = Id(o);
  const std::string shape = o.Choice("shape", {"general", "rectangle", "circle", "pipe"}, "general");
  st::Section s;
  if (shape == "rectangle") {
    s = st::RectangleSection(id, o.PositiveNumber("b_m"), o.PositiveNumber("h_m"));
  } else if (shape == "circle") {
    s = st::CircleSection(id, o.PositiveNumber("d_m"));
  } else if (shape == "pipe") {
    const double d = o.PositiveNumber("d_m"), t = o.PositiveNumber("t_m");
    if (2 * t > d) o.Fail("t_m", "a wall thickness <= d_m / 2");
    s = st::PipeSection(id, d, t);
  } else {
    s.id = id;
    s.area_m2 = o.PositiveNumber("A_m2");
    s.iy_m4 = o.NonNegativeNumber("Iy_m4", 0.0);
    s.iz_m4 = o.NonNegativeNumber("Iz_m4", 0.0);
    s.j_m4 = o.NonNegativeNumber("J_m4", 0.0);
  }
  s.shear_area_y_m2 = o.NonNegativeNumber("Ay_m2", 0.0);
  s.shear_area_z_m2 = o.NonNegativeNumber("Az_m2", 0.0);
  o.Finish();
  return s;
}

}  // namespace

structure::Model ReadModelFile(const std::string& file) {
  const nlohmann::json root = ReadJsonFile(file);
  JsonObject top(root, file, "");
  top.Choice("model", {"structure"});
  st::Model m;
  m.mass_kind = top.Choice("mass", {"consistent", "lumped"}, "consistent") == "lumped"
                    ? st::MassKind::kLumped
                    : st::MassKind::kConsistent;
  for (auto& o : top.ObjectArray("nodes", true)) {
    const int id = Id(o);
    const Eigen::Vector3d x = Vec3(o, "xyz_m");
    m.AddNode(id, x[0], x[1], x[2]);
    o.Finish();
  }
  for (auto& o : top.ObjectArray("materials", true)) {
    st::Material mat;
    mat.id = Id(o);
    mat.youngs_modulus_Pa = o.PositiveNumber("E_Pa");
    if (o.Has("G_Pa")) mat.shear_modulus_Pa = o.PositiveNumber("G_Pa");
    if (o.Has("nu")) {
      const double nu = o.Number("nu");
      if (!(nu > -1.0 && nu < 0.5)) o.Fail("nu", "a Poisson ratio in (-1, 0.5)");
      mat.poisson_ratio = nu;
    }
    mat.density_kg_per_m3 = o.NonNegativeNumber("density_kg_per_m3", 0.0);
    o.Finish();
    m.materials.push_back(mat);
  }
  for (auto& o : top.ObjectArray("sections", true)) m.sections.push_back(ReadSection(o));
  for (auto& o : top.ObjectArray("trusses", false)) {
    m.trusses.push_back(TwoNodeElement<st::Truss>(o));
    o.Finish();
  }
  for (auto& o : top.ObjectArray("beams", false)) {
    st::Beam b = TwoNodeElement<st::Beam>(o);
    b.reference = Vec3(o, "reference");
    o.Finish();
    m.beams.push_back(b);
  }
  for (auto& o : top.ObjectArray("masses", false)) {
    st::PointMass pm;
    pm.id = Id(o);
    pm.node = Id(o, "node");
    pm.mass_kg = o.NonNegativeNumber("mass_kg", 0.0);
    if (o.Has("rotary_inertia_kg_m2")) pm.rotary_inertia_kg_m2 = Vec3(o, "rotary_inertia_kg_m2");
    o.Finish();
    m.point_masses.push_back(pm);
  }
  for (auto& o : top.ObjectArray("springs", false)) {
    st::GroundSpring sp;
    sp.id = Id(o);
    sp.node = Id(o, "node");
    sp.dof = Dof(o, "dof");
    sp.stiffness_N_per_m = o.NonNegativeNumber("stiffness_N_per_m", 0.0);
    sp.damping_N_s_per_m = o.NonNegativeNumber("damping_N_s_per_m", 0.0);
    o.Finish();
    m.springs.push_back(sp);
  }
  for (auto& o : top.ObjectArray("supports", false)) {
    const int node = Id(o, "node");
    if (o.Has("fixed")) {
      // "all" or a list of dof names
      const std::string path = o.PathOf("fixed");
      bool all = false;
      std::vector<std::string> names;
      try {
        if (o.Choice("fixed", {"all"}) == "all") all = true;
      } catch (const InputError&) {
        names = o.StringArray("fixed");
      }
      if (all) {
        m.FixAll(node);
      } else {
        st::Support s;
        s.node = node;
        for (const auto& n : names) {
          const auto it = DofNames().find(n);
          if (it == DofNames().end())
            throw InputError(file + ": " + path + ": expected \"all\" or dof names (ux, uy, uz, rx, ry, rz), got \"" + n + "\"");
          s.fixed[it->second] = true;
        }
        m.supports.push_back(s);
      }
    } else {
      o.Fail("fixed", "\"all\" or a list of dof names (ux, uy, uz, rx, ry, rz)");
    }
    o.Finish();
  }
  top.Finish();
  return m;
}

}  // namespace rq
