#include "studies/io/model_file.h"

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "core/structure/assembly.h"
#include "core/structure/beam_element.h"
#include "core/structure/rail_line.h"
#include "core/structure/sections.h"
#include "core/structure/shell_element.h"
#include "core/structure/solid_element.h"
#include "core/structure/truss_element.h"
#include "core/structure/viaduct.h"
#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/io/viaduct_file.h"
#include "studies/io/limits.h"

namespace rq {
namespace {

namespace st = structure;

int Dof(JsonObject& o, const std::string& key) {
  return st::DofIndex(o.Choice(key, st::DofNameList()));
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

// `count` node ids (any number >= min_count when count < 0).
std::vector<int> NodeIds(JsonObject& o, const std::string& key, int count, int min_count = 2) {
  const auto v = o.NumberArray(key, count);
  std::ostringstream what;
  if (count < 0) what << "a list of at least " << min_count << " node ids";
  else what << count << " node ids";
  if (static_cast<int>(v.size()) < (count < 0 ? min_count : count)) o.Fail(key, what.str());
  std::vector<int> ids;
  for (double x : v) {
    // (range first: converting a double beyond int's range is undefined)
    if (!(x >= 0 && x <= 2e9) || x != static_cast<int>(x)) o.Fail(key, what.str());
    ids.push_back(static_cast<int>(x));
  }
  return ids;
}

std::pair<int, int> TwoNodes(JsonObject& o) {
  const std::vector<int> v = NodeIds(o, "nodes", 2);
  return {v[0], v[1]};
}

template <std::size_t N>
std::array<int, N> FixedNodes(JsonObject& o) {
  const std::vector<int> v = NodeIds(o, "nodes", static_cast<int>(N));
  std::array<int, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

// a core check of one entry, run while reading it: its refusal (which names the element by
// its id only) then names the file and the entry's JSON path
template <typename F>
void AtEntry(const JsonObject& o, F&& check) {
  try {
    check();
  } catch (const InputError& e) {
    throw InputError(o.Where() + ": " + e.what());
  }
}

// ids are unique within a list: the second entry with an id is refused at its own path
void Unique(JsonObject& o, std::set<int>& ids, int id, const char* list) {
  if (!ids.insert(id).second)
    o.Fail("id", std::string("an id no earlier entry of ") + list + " has (" + std::to_string(id) +
                     " is used twice)");
}

st::LineFoundation ReadFoundation(JsonObject& o) {
  st::LineFoundation f;
  f.lateral_N_per_m2 = o.NonNegativeNumber("lateral_N_per_m2", 0.0);
  f.vertical_N_per_m2 = o.NonNegativeNumber("vertical_N_per_m2", 0.0);
  f.roll_N_per_rad = o.NonNegativeNumber("roll_N_per_rad", 0.0);
  f.lateral_N_s_per_m2 = o.NonNegativeNumber("lateral_N_s_per_m2", 0.0);
  f.vertical_N_s_per_m2 = o.NonNegativeNumber("vertical_N_s_per_m2", 0.0);
  f.roll_N_s_per_rad = o.NonNegativeNumber("roll_N_s_per_rad", 0.0);
  if (o.Has("to_line")) f.to_line = Id(o, "to_line");
  o.Finish();
  return f;
}

st::NonlinearSpring ReadNonlinearSpring(JsonObject& o) {
  st::NonlinearSpring sp;
  sp.id = Id(o);
  sp.node_i = Id(o, "node");
  if (o.Has("to_node")) sp.node_j = Id(o, "to_node");
  sp.dof = Dof(o, "dof");
  const std::string law = o.Choice("law", {"bilinear", "gap", "hysteretic"});
  sp.law = law == "gap"        ? st::NonlinearSpring::Law::kGap
           : law == "bilinear" ? st::NonlinearSpring::Law::kBilinear
                               : st::NonlinearSpring::Law::kHysteretic;
  sp.stiffness_N_per_m = o.PositiveNumber("stiffness_N_per_m");
  if (sp.law == st::NonlinearSpring::Law::kGap) {
    sp.gap_m = o.NonNegativeNumber("gap_m", 0.0);
    const long long dir = o.Integer("gap_direction", 1);
    if (dir != 1 && dir != -1) o.Fail("gap_direction", "+1 (closes as d grows) or -1");
    sp.gap_direction = static_cast<int>(dir);
  } else {
    sp.yield_force_N = o.PositiveNumber("yield_force_N");
    sp.post_yield_stiffness_N_per_m = o.NonNegativeNumber("post_yield_stiffness_N_per_m", 0.0);
    if (sp.law == st::NonlinearSpring::Law::kHysteretic &&
        sp.post_yield_stiffness_N_per_m >= sp.stiffness_N_per_m)
      o.Fail("post_yield_stiffness_N_per_m", "a hardening stiffness below stiffness_N_per_m");
  }
  sp.damping_N_s_per_m = o.NonNegativeNumber("damping_N_s_per_m", 0.0);
  o.Finish();
  return sp;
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
  const std::string shape =
      o.Choice("shape", {"general", "rectangle", "circle", "pipe", "i_section"}, "general");
  st::Section s;
  if (shape == "rectangle") {
    s = st::RectangleSection(id, o.PositiveNumber("b_m"), o.PositiveNumber("h_m"));
  } else if (shape == "circle") {
    s = st::CircleSection(id, o.PositiveNumber("d_m"));
  } else if (shape == "i_section") {
    s = st::ISection(id, o.PositiveNumber("h_m"), o.PositiveNumber("b_m"), o.PositiveNumber("tf_m"),
                     o.PositiveNumber("tw_m"));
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
  // a parametric viaduct (studies/io/viaduct_file.h) builds its model
  if (root.is_object() && root.contains("model") && root["model"] == "viaduct") {
    // its groups: pier_bases, pier_tops, pier_<k>_base, pier_<k>_top, slab, rails, tracks
    st::ViaductParameters p = ReadViaductFile(file);
    try {
      return st::BuildViaduct(p).model;
    } catch (const InputError& e) {  // the builder's checks know neither file nor path
      throw InputError(file + ": /viaduct: " + e.what());
    }
  }
  JsonObject top(root, file, "");
  top.Choice("model", {"structure"});
  st::Model m;
  m.mass_kind = top.Choice("mass", {"consistent", "lumped"}, "consistent") == "lumped"
                    ? st::MassKind::kLumped
                    : st::MassKind::kConsistent;
  {
    // the model size before any node is built: 6 dofs per node (--max-model-dofs)
    const double n = top.Has("nodes") && top.Value("nodes").is_array()
                         ? static_cast<double>(top.Value("nodes").size())
                         : 0.0;
    const double dofs = 6.0 * n;
    if (dofs > static_cast<double>(Limits().max_model_dofs))
      RefuseBeyondLimit(file + ": /nodes", "dofs (6 per node)", dofs,
                        static_cast<double>(Limits().max_model_dofs), "--max-model-dofs");
  }
  std::set<int> node_ids, material_ids, section_ids;
  std::unordered_map<int, int> node_index;  // node id -> its index in m.nodes
  // a defined node's position, for the element checks below
  const auto xyz = [&](int id) -> const Eigen::Vector3d& { return m.nodes[node_index.at(id)].x_m; };
  for (auto& o : top.ObjectArray("nodes", true)) {
    const int id = Id(o);
    const Eigen::Vector3d x = Vec3(o, "xyz_m");
    o.Finish();
    Unique(o, node_ids, id, "/nodes");
    m.AddNode(id, x[0], x[1], x[2]);
    node_index[id] = static_cast<int>(m.nodes.size()) - 1;
  }
  // a node an element names must be in /nodes: refused here with the element's JSON path
  // (the assembly's own check knows neither the file nor the path)
  const auto defined = [&](JsonObject& o, const std::string& key, const auto& ids) {
    for (int id : ids)
      if (!node_ids.count(id))
        o.Fail(key, "ids of nodes defined in /nodes (node " + std::to_string(id) + " is not)");
  };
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
    Unique(o, material_ids, mat.id, "/materials");
    m.materials.push_back(mat);
  }
  const auto material = [&](int id) -> const st::Material& {
    return *std::find_if(m.materials.begin(), m.materials.end(),
                         [id](const st::Material& x) { return x.id == id; });
  };
  for (auto& o : top.ObjectArray("sections", true)) {
    m.sections.push_back(ReadSection(o));
    Unique(o, section_ids, m.sections.back().id, "/sections");
  }
  // an element's material and section must be defined too
  const auto has = [&](JsonObject& o, const std::string& key, int id, const std::set<int>& ids,
                       const char* list) {
    if (!ids.count(id))
      o.Fail(key, std::string("the id of an entry of ") + list + " (" + std::to_string(id) +
                      " is not one)");
  };
  // each list's ids, and the element checks of the core (a zero length, a reference
  // along the axis, a distorted shell or solid, a material without G or nu) at the entry
  std::set<int> truss_ids, beam_ids, mass_ids, spring_ids, node_spring_ids, nonlinear_ids,
      shell_ids, solid_ids, link_ids, line_ids;
  for (auto& o : top.ObjectArray("trusses", false)) {
    const st::Truss t = TwoNodeElement<st::Truss>(o);
    o.Finish();
    Unique(o, truss_ids, t.id, "/trusses");
    defined(o, "nodes", std::vector<int>{t.node_i, t.node_j});
    has(o, "material", t.material, material_ids, "/materials");
    has(o, "section", t.section, section_ids, "/sections");
    double length = 0.0;
    AtEntry(o, [&] { st::TrussAxis(t.id, xyz(t.node_i), xyz(t.node_j), length); });
    m.trusses.push_back(t);
  }
  for (auto& o : top.ObjectArray("beams", false)) {
    st::Beam b = TwoNodeElement<st::Beam>(o);
    b.reference = Vec3(o, "reference");
    o.Finish();
    Unique(o, beam_ids, b.id, "/beams");
    defined(o, "nodes", std::vector<int>{b.node_i, b.node_j});
    has(o, "material", b.material, material_ids, "/materials");
    has(o, "section", b.section, section_ids, "/sections");
    AtEntry(o, [&] {
      st::BeamAxes(b.id, xyz(b.node_i), xyz(b.node_j), b.reference);
      st::ShearModulus(material(b.material));
    });
    m.beams.push_back(b);
  }
  for (auto& o : top.ObjectArray("masses", false)) {
    st::PointMass pm;
    pm.id = Id(o);
    pm.node = Id(o, "node");
    pm.mass_kg = o.NonNegativeNumber("mass_kg", 0.0);
    if (o.Has("rotary_inertia_kg_m2")) pm.rotary_inertia_kg_m2 = Vec3(o, "rotary_inertia_kg_m2");
    o.Finish();
    Unique(o, mass_ids, pm.id, "/masses");
    defined(o, "node", std::vector<int>{pm.node});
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
    Unique(o, spring_ids, sp.id, "/springs");
    defined(o, "node", std::vector<int>{sp.node});
    m.springs.push_back(sp);
  }
  for (auto& o : top.ObjectArray("node_springs", false)) {
    st::NodeSpring sp;
    sp.id = Id(o);
    std::tie(sp.node_i, sp.node_j) = TwoNodes(o);
    sp.dof = Dof(o, "dof");
    sp.stiffness_N_per_m = o.NonNegativeNumber("stiffness_N_per_m", 0.0);
    sp.damping_N_s_per_m = o.NonNegativeNumber("damping_N_s_per_m", 0.0);
    o.Finish();
    Unique(o, node_spring_ids, sp.id, "/node_springs");
    defined(o, "nodes", std::vector<int>{sp.node_i, sp.node_j});
    AtEntry(o, [&] { st::CheckNodeSpring(sp, xyz(sp.node_i), xyz(sp.node_j)); });
    m.node_springs.push_back(sp);
  }
  for (auto& o : top.ObjectArray("nonlinear_springs", false)) {
    m.nonlinear_springs.push_back(ReadNonlinearSpring(o));
    Unique(o, nonlinear_ids, m.nonlinear_springs.back().id, "/nonlinear_springs");
    defined(o, "node", std::vector<int>{m.nonlinear_springs.back().node_i});
    if (const auto j = m.nonlinear_springs.back().node_j) defined(o, "to_node", std::vector<int>{*j});
  }
  for (auto& o : top.ObjectArray("shells", false)) {
    st::Shell e;
    e.id = Id(o);
    e.nodes = FixedNodes<4>(o);
    e.material = Id(o, "material");
    e.thickness_m = o.PositiveNumber("thickness_m");
    o.Finish();
    Unique(o, shell_ids, e.id, "/shells");
    defined(o, "nodes", e.nodes);
    has(o, "material", e.material, material_ids, "/materials");
    AtEntry(o, [&] {
      const st::Material& mat = material(e.material);
      std::array<Eigen::Vector3d, 4> x;
      for (int k = 0; k < 4; ++k) x[k] = xyz(e.nodes[k]);
      st::ShellMatrices(e.id, x, {mat.youngs_modulus_Pa, st::PoissonRatio(mat, "shell", e.id),
                                  mat.density_kg_per_m3, e.thickness_m}, m.mass_kind);
    });
    m.shells.push_back(e);
  }
  for (auto& o : top.ObjectArray("solids", false)) {
    st::Solid e;
    e.id = Id(o);
    e.nodes = FixedNodes<8>(o);
    e.material = Id(o, "material");
    o.Finish();
    Unique(o, solid_ids, e.id, "/solids");
    defined(o, "nodes", e.nodes);
    has(o, "material", e.material, material_ids, "/materials");
    AtEntry(o, [&] {
      const st::Material& mat = material(e.material);
      std::array<Eigen::Vector3d, 8> x;
      for (int k = 0; k < 8; ++k) x[k] = xyz(e.nodes[k]);
      st::SolidMatrices(e.id, x, {mat.youngs_modulus_Pa, st::PoissonRatio(mat, "solid", e.id),
                                  mat.density_kg_per_m3}, m.mass_kind);
    });
    m.solids.push_back(e);
  }
  std::vector<JsonObject> links = top.ObjectArray("rigid_links", false);
  std::set<int> slaves;
  for (auto& o : links) {
    st::RigidLink r;
    r.id = Id(o);
    r.master = Id(o, "master");
    r.slave = Id(o, "slave");
    o.Finish();
    Unique(o, link_ids, r.id, "/rigid_links");
    defined(o, "master", std::vector<int>{r.master});
    defined(o, "slave", std::vector<int>{r.slave});
    if (r.slave == r.master) o.Fail("slave", "a node other than the master");
    if (!slaves.insert(r.slave).second) o.Fail("slave", "a node no earlier link has as its slave");
    m.rigid_links.push_back(r);
  }
  for (std::size_t k = 0; k < links.size(); ++k)
    if (slaves.count(m.rigid_links[k].master))
      links[k].Fail("master", "a node that is no link's slave (chains are not supported: link to the "
                              "chain's first master)");
  for (auto& o : top.ObjectArray("rail_lines", false)) {
    st::RailLine r;
    r.id = Id(o);
    r.name = o.String("name", "rail");
    r.nodes = NodeIds(o, "nodes", -1);
    r.material = Id(o, "material");
    r.section = Id(o, "section");
    if (o.Has("up")) r.up = Vec3(o, "up");
    if (auto f = o.OptionalObject("foundation")) r.foundation = ReadFoundation(*f);
    o.Finish();
    Unique(o, line_ids, r.id, "/rail_lines");
    defined(o, "nodes", r.nodes);
    has(o, "material", r.material, material_ids, "/materials");
    has(o, "section", r.section, section_ids, "/sections");
    m.rail_lines.push_back(r);
    // its elements: a zero length, an up vector along the line, a material without G
    AtEntry(o, [&] { st::LineElements(m, static_cast<int>(m.rail_lines.size()) - 1, node_index); });
  }
  for (auto& o : top.ObjectArray("groups", false)) {
    st::NodeGroup g;
    g.name = o.String("name");
    g.nodes = NodeIds(o, "nodes", -1, 1);
    o.Finish();
    for (const st::NodeGroup& other : m.groups)
      if (other.name == g.name) o.Fail("name", "a name no earlier group has (\"" + g.name + "\" is used twice)");
    defined(o, "nodes", g.nodes);
    m.groups.push_back(g);
  }
  for (auto& o : top.ObjectArray("supports", false)) {
    const int node = Id(o, "node");
    defined(o, "node", std::vector<int>{node});
    if (slaves.count(node))
      o.Fail("node", "a node that is no rigid link's slave (support its master instead)");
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
          const int d = st::DofIndex(n);
          if (d < 0)
            throw InputError(file + ": " + path + ": expected \"all\" or dof names (ux, uy, uz, rx, ry, rz), got \"" + n + "\"");
          s.fixed[d] = true;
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
