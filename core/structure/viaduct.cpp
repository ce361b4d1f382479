#include "core/structure/viaduct.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "core/structure/sections.h"
#include "core/verify.h"

namespace rq::structure {
namespace {

[[noreturn]] void Refuse(const std::string& field, const std::string& expected, double got) {
  std::ostringstream os;
  os << "viaduct: " << field << ": expected " << expected << ", got " << got;
  throw InputError(os.str());
}

void Positive(const std::string& field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) Refuse(field, "a number > 0", v);
}

void NonNegative(const std::string& field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) Refuse(field, "a number >= 0", v);
}

void AtLeast(const std::string& field, int v, int min) {
  if (v < min) Refuse(field, "an integer >= " + std::to_string(min), v);
}

void CheckMaterial(const std::string& name, const ViaductMaterial& m) {
  Positive(name + ".youngs_modulus_Pa", m.youngs_modulus_Pa);
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    Refuse(name + ".poisson_ratio", "a Poisson ratio in (-1, 0.5)", m.poisson_ratio);
  NonNegative(name + ".density_kg_per_m3", m.density_kg_per_m3);
}

// every spring of a connection must hold: a zero leaves the rail or track free there
void CheckSprings(const std::string& name, const ConnectionSprings& s) {
  Positive(name + ".longitudinal", s.longitudinal);
  Positive(name + ".lateral", s.lateral);
  Positive(name + ".vertical", s.vertical);
  Positive(name + ".roll", s.roll);
  NonNegative(name + ".longitudinal_damping", s.longitudinal_damping);
  NonNegative(name + ".lateral_damping", s.lateral_damping);
  NonNegative(name + ".vertical_damping", s.vertical_damping);
  NonNegative(name + ".roll_damping", s.roll_damping);
}

// y of column line c (centred on the deck axis)
double ColumnY(const ViaductParameters& p, int c) {
  return (c - 0.5 * (p.columns_per_frame - 1)) * p.column_spacing_m;
}

// sorted values with those closer than tol merged into the first
std::vector<double> Merge(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  std::vector<double> out;
  for (double x : v)
    if (out.empty() || x - out.back() > tol) out.push_back(x);
  return out;
}

// index of x in sorted stations (within tol); -1 when absent
int IndexOf(const std::vector<double>& stations, double x, double tol) {
  auto it = std::lower_bound(stations.begin(), stations.end(), x - tol);
  if (it == stations.end() || std::fabs(*it - x) > tol) return -1;
  return static_cast<int>(it - stations.begin());
}

// k step for k = 0, 1, ... up to length, plus length itself when the grid misses it
std::vector<double> Grid(double step, double length, bool close_at_end) {
  std::vector<double> out;
  const double count = std::floor(length / step + 1e-9);
  RQ_VERIFY(count >= 0.0 && count < 1e8, "viaduct: " << count << " stations of " << step
                                                      << " m on " << length << " m (the reader caps the model size)");
  const int n = static_cast<int>(count);
  for (int k = 0; k <= n; ++k) out.push_back(k * step);
  if (close_at_end && length - out.back() > 1e-9 * length) out.push_back(length);
  return out;
}

class Builder {
 public:
  explicit Builder(const ViaductParameters& p) : p_(p) { v_.model.mass_kind = p.mass_kind; }

  Viaduct Build();

 private:
  int Node(double x, double y, double z) {
    v_.model.AddNode(next_node_, x, y, z);
    return next_node_++;
  }
  void Link(int master, int slave) {
    master_of_[slave] = master;
    v_.model.rigid_links.push_back({next_link_++, master, slave});
  }
  int MasterOf(int node) const {
    auto it = master_of_.find(node);
    return it == master_of_.end() ? node : it->second;
  }
  void AddBeam(int i, int j, int material, int section, const Eigen::Vector3d& reference) {
    v_.model.beams.push_back({next_beam_++, i, j, material, section, reference});
  }
  // springs from helper node i to node j, the set scaled by `scale` (a tributary length)
  void Springs(int i, int j, const ConnectionSprings& s, double scale) {
    auto add = [&](int dof, double k, double c) {
      v_.model.node_springs.push_back({next_spring_++, i, j, dof, k * scale, c * scale});
    };
    add(kUx, s.longitudinal, s.longitudinal_damping);
    add(kUy, s.lateral, s.lateral_damping);
    add(kUz, s.vertical, s.vertical_damping);
    add(kRx, s.roll, s.roll_damping);
  }
  void Frame();
  void Slab();
  void Track(int t);
  // named node groups for the studies: pier_bases, pier_tops, pier_<k>_base, pier_<k>_top
  // (k = 1 .. n_spans + 1, the seed's pier numbering), slab, rails, tracks
  void Groups();

  const ViaductParameters& p_;
  Viaduct v_;
  int next_node_ = 1, next_link_ = 1, next_beam_ = 1, next_spring_ = 1, next_mass_ = 1;
  int next_line_ = 1;
  std::unordered_map<int, int> master_of_;
  // mesh
  std::vector<double> xs_, ys_;
  std::vector<int> column_iy_;                // (columns_per_frame) y index of column line c
  std::vector<std::vector<int>> beam_node_;   // [column line][ix] longitudinal-beam nodes
  std::vector<std::vector<int>> cross_node_;  // [frame][iy] transverse-beam nodes (0: none)
  std::vector<std::vector<int>> slab_node_;   // [ix][iy]
  double z_slab_ = 0.0;
};

enum : int { kConcrete = 1, kTrackConcrete = 2, kSteel = 3 };
enum : int { kColumn = 1, kLongBeam = 2, kCrossBeam = 3, kLadder = 4, kPipe = 5, kRail = 6 };

void Builder::Frame() {
  const int n_frames = p_.n_spans + 1, nc = p_.columns_per_frame;
  const int nx = static_cast<int>(xs_.size());
  const double h = p_.pier_height_m;
  // longitudinal beams along each column line, one node per slab station
  beam_node_.assign(nc, std::vector<int>(nx, 0));
  for (int c = 0; c < nc; ++c) {
    for (int ix = 0; ix < nx; ++ix) beam_node_[c][ix] = Node(xs_[ix], ColumnY(p_, c), h);
    for (int ix = 0; ix + 1 < nx; ++ix)
      AddBeam(beam_node_[c][ix], beam_node_[c][ix + 1], kConcrete, kLongBeam, {0, 1, 0});
  }
  // columns, fixed at the base; the top is the beam joint
  v_.groups.pier_base_nodes.assign(n_frames, std::vector<int>(nc, 0));
  v_.groups.pier_top_nodes.assign(n_frames, std::vector<int>(nc, 0));
  for (int i = 0; i < n_frames; ++i) {
    const int ix = i * p_.slab_divisions_per_span;
    v_.groups.frame_x_m.push_back(xs_[ix]);
    for (int c = 0; c < nc; ++c) {
      int below = Node(xs_[ix], ColumnY(p_, c), 0.0);
      v_.model.FixAll(below);
      v_.groups.pier_base_nodes[i][c] = below;
      for (int e = 1; e <= p_.column_elements; ++e) {
        const int above = e == p_.column_elements
                              ? beam_node_[c][ix]
                              : Node(xs_[ix], ColumnY(p_, c), h * e / p_.column_elements);
        AddBeam(below, above, kConcrete, kColumn, {1, 0, 0});
        below = above;
      }
      v_.groups.pier_top_nodes[i][c] = beam_node_[c][ix];
    }
  }
  // transverse beams between the outer columns, one node per slab line
  cross_node_.assign(n_frames, std::vector<int>(ys_.size(), 0));
  if (nc < 2) return;
  for (int i = 0; i < n_frames; ++i) {
    const int ix = i * p_.slab_divisions_per_span;
    for (int iy = column_iy_.front(); iy <= column_iy_.back(); ++iy) {
      const auto col = std::find(column_iy_.begin(), column_iy_.end(), iy);
      cross_node_[i][iy] = col != column_iy_.end() ? beam_node_[col - column_iy_.begin()][ix]
                                                   : Node(xs_[ix], ys_[iy], h);
      if (iy > column_iy_.front())
        AddBeam(cross_node_[i][iy - 1], cross_node_[i][iy], kConcrete, kCrossBeam, {1, 0, 0});
    }
  }
}

void Builder::Slab() {
  const int nx = static_cast<int>(xs_.size()), ny = static_cast<int>(ys_.size());
  slab_node_.assign(nx, std::vector<int>(ny, 0));
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy) {
      const int n = Node(xs_[ix], ys_[iy], z_slab_);
      slab_node_[ix][iy] = n;
      v_.groups.slab_nodes.push_back(n);
      const auto col = std::find(column_iy_.begin(), column_iy_.end(), iy);
      const bool frame_station = ix % p_.slab_divisions_per_span == 0;
      if (col != column_iy_.end()) {
        Link(beam_node_[col - column_iy_.begin()][ix], n);
      } else if (frame_station && cross_node_[ix / p_.slab_divisions_per_span][iy] != 0) {
        Link(cross_node_[ix / p_.slab_divisions_per_span][iy], n);
      }
    }
  // counter-clockwise seen from above: the normal is +z
  int id = 1;
  for (int ix = 0; ix + 1 < nx; ++ix)
    for (int iy = 0; iy + 1 < ny; ++iy)
      v_.model.shells.push_back({id++,
                                 {slab_node_[ix][iy], slab_node_[ix + 1][iy],
                                  slab_node_[ix + 1][iy + 1], slab_node_[ix][iy + 1]},
                                 kConcrete,
                                 p_.slab_thickness_m});
  // parapets: a point mass per edge node over its tributary length
  if (p_.edge_mass_kg_per_m > 0.0)
    for (int ix = 0; ix < nx; ++ix) {
      const double lo = ix > 0 ? xs_[ix] - xs_[ix - 1] : 0.0;
      const double hi = ix + 1 < nx ? xs_[ix + 1] - xs_[ix] : 0.0;
      const double m = p_.edge_mass_kg_per_m * 0.5 * (lo + hi);
      for (int iy : {0, ny - 1})
        v_.model.point_masses.push_back({next_mass_++, slab_node_[ix][iy], m, {0, 0, 0}});
    }
}

void Builder::Track(int t) {
  const double length = p_.n_spans * p_.span_m, tol = 1e-9 * length;
  const std::vector<double> pads = Grid(p_.pad_spacing_m, length, true);
  const std::vector<double> pipes = Grid(p_.pipe_spacing_m, length, false);
  std::vector<double> all = pads;
  all.insert(all.end(), xs_.begin(), xs_.end());
  all.insert(all.end(), pipes.begin(), pipes.end());
  const std::vector<double> stations = Merge(all, tol);
  const double z_l = v_.groups.z_track_m, z_r = v_.groups.z_rail_m;
  std::vector<int> ladder[2];
  for (int side = 0; side < 2; ++side) {
    const double y = p_.track_centres_y_m[t] + (side == 0 ? -0.5 : 0.5) * p_.rail_spacing_m;
    // ladder beam ("track" line)
    for (double x : stations) ladder[side].push_back(Node(x, y, z_l));
    RailLine track{next_line_++,   "track", ladder[side],
                   kTrackConcrete, kLadder, Eigen::Vector3d::UnitZ(),
                   std::nullopt};
    v_.groups.track_lines.push_back(track.id);
    v_.groups.n_track_nodes += static_cast<int>(ladder[side].size());
    v_.model.rail_lines.push_back(std::move(track));
    // rail on pads: helper at the rail node, carried rigidly by the ladder beam below
    std::vector<int> rail;
    for (double x : pads) {
      const int r = Node(x, y, z_r);
      rail.push_back(r);
      const int helper = Node(x, y, z_r);
      const int below = ladder[side][IndexOf(stations, x, tol)];
      Link(below, helper);
      Springs(helper, r, p_.pad, 1.0);
      ++v_.groups.n_pads;
    }
    RailLine rail_line{next_line_++, "rail", rail, kSteel, kRail, Eigen::Vector3d::UnitZ(),
                       std::nullopt};
    v_.groups.rail_lines.push_back(rail_line.id);
    v_.groups.n_rail_nodes += static_cast<int>(rail.size());
    v_.model.rail_lines.push_back(std::move(rail_line));
    // track supports at the slab stations: helper at the ladder node, carried by the slab
    const int iy = IndexOf(ys_, y, 1e-9 * p_.deck_width_m);
    RQ_VERIFY(iy >= 0, "ladder beam line y = " << y << " is not a slab line");
    for (std::size_t ix = 0; ix < xs_.size(); ++ix) {
      const double lo = ix > 0 ? xs_[ix] - xs_[ix - 1] : 0.0;
      const double hi = ix + 1 < xs_.size() ? xs_[ix + 1] - xs_[ix] : 0.0;
      const int l = ladder[side][IndexOf(stations, xs_[ix], tol)];
      const int helper = Node(xs_[ix], y, z_l);
      Link(MasterOf(slab_node_[ix][iy]), helper);
      Springs(helper, l, p_.support, 0.5 * (lo + hi));
      ++v_.groups.n_track_supports;
    }
  }
  // steel pipes tying the two ladder beams
  for (double x : pipes) {
    const int k = IndexOf(stations, x, tol);
    AddBeam(ladder[0][k], ladder[1][k], kSteel, kPipe, {1, 0, 0});
    ++v_.groups.n_pipes;
  }
  // guards, as data
  for (const GuardParameters& g : p_.guards) {
    GuardGeometry gg;
    gg.track = t;
    const double y = p_.track_centres_y_m[t] + g.lateral_offset_m;
    // the guard belongs to the ladder beam on its side of the track centre
    const int side = g.lateral_offset_m < 0.0 ? 0 : 1;
    gg.track_line = v_.groups.track_lines[v_.groups.track_lines.size() - 2 + side];
    gg.y_m = y;
    gg.z_top_m = z_l + 0.5 * p_.ladder_beam_depth_m + g.height_m;
    gg.height_m = g.height_m;
    gg.thickness_m = g.thickness_m;
    v_.groups.guards.push_back(gg);
  }
}

}  // namespace

namespace {

Viaduct Builder::Build() {
  const ViaductParameters& p = p_;
  Model& m = v_.model;
  m.materials.push_back({kConcrete, p.concrete.youngs_modulus_Pa, std::nullopt,
                         p.concrete.poisson_ratio, p.concrete.density_kg_per_m3});
  m.materials.push_back({kTrackConcrete, p.track_concrete.youngs_modulus_Pa, std::nullopt,
                         p.track_concrete.poisson_ratio, p.track_concrete.density_kg_per_m3});
  m.materials.push_back({kSteel, p.steel.youngs_modulus_Pa, std::nullopt, p.steel.poisson_ratio,
                         p.steel.density_kg_per_m3});
  // column: local y = global x, local z = global y (reference x)
  m.sections.push_back(RectangleSection(kColumn, p.column_size_x_m, p.column_size_y_m));
  m.sections.push_back(
      RectangleSection(kLongBeam, p.longitudinal_beam_width_m, p.longitudinal_beam_depth_m));
  m.sections.push_back(
      RectangleSection(kCrossBeam, p.transverse_beam_width_m, p.transverse_beam_depth_m));
  m.sections.push_back(RectangleSection(kLadder, p.ladder_beam_width_m, p.ladder_beam_depth_m));
  m.sections.push_back(PipeSection(kPipe, p.pipe_diameter_m, p.pipe_wall_m));
  Section rail;
  rail.id = kRail;
  rail.area_m2 = p.rail_area_m2;
  rail.iy_m4 = p.rail_iy_m4;
  rail.iz_m4 = p.rail_iz_m4;
  rail.j_m4 = p.rail_j_m4;
  m.sections.push_back(rail);

  // levels
  const double d_max = std::max(p.longitudinal_beam_depth_m, p.transverse_beam_depth_m);
  z_slab_ = p.pier_height_m + 0.5 * (d_max + p.slab_thickness_m);
  v_.groups.z_slab_m = z_slab_;
  v_.groups.z_track_m =
      z_slab_ + 0.5 * p.slab_thickness_m + p.support_gap_m + 0.5 * p.ladder_beam_depth_m;
  v_.groups.z_rail_m = v_.groups.z_track_m + 0.5 * p.ladder_beam_depth_m + p.pad_thickness_m +
                       p.rail_centroid_height_m;

  // slab stations: x uniform per span; y through the edges, the column lines and the
  // ladder-beam lines, each interval cut into pieces no wider than deck_width / divisions
  const double length = p.n_spans * p.span_m;
  for (int k = 0; k <= p.n_spans * p.slab_divisions_per_span; ++k)
    xs_.push_back(length * k / (p.n_spans * p.slab_divisions_per_span));
  const double half = 0.5 * p.deck_width_m, tol_y = 1e-9 * p.deck_width_m;
  std::vector<double> lines = {-half, half};
  for (int c = 0; c < p.columns_per_frame; ++c) lines.push_back(ColumnY(p, c));
  for (double yc : p.track_centres_y_m) {
    lines.push_back(yc - 0.5 * p.rail_spacing_m);
    lines.push_back(yc + 0.5 * p.rail_spacing_m);
  }
  lines = Merge(lines, tol_y);
  // two slab lines (column, ladder beam, edge) nearly on top of each other would leave a
  // strip of slivers: refuse shells longer than 20 times their width
  const double dx = p.span_m / p.slab_divisions_per_span;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k)
    if (lines[k + 1] - lines[k] < dx / 20) {
      std::ostringstream os;
      os << "viaduct: the slab lines y = " << lines[k] << " and y = " << lines[k + 1]
         << " m (column lines, ladder beams, deck edges) are " << lines[k + 1] - lines[k]
         << " m apart, a strip of shells " << dx << " m long: make them coincide or at least "
         << dx / 20 << " m apart (track_centres_y_m, column_spacing_m)";
      throw InputError(os.str());
    }
  const double max_width = p.deck_width_m / p.slab_divisions_across;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    const double a = lines[k], b = lines[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / max_width - 1e-9)));
    for (int j = 0; j < n; ++j) ys_.push_back(a + (b - a) * j / n);
  }
  ys_.push_back(half);
  for (int c = 0; c < p.columns_per_frame; ++c) {
    column_iy_.push_back(IndexOf(ys_, ColumnY(p, c), tol_y));
    RQ_VERIFY(column_iy_.back() >= 0, "column line " << c << " is not a slab line");
  }

  Frame();
  Slab();
  for (int t = 0; t < static_cast<int>(p.track_centres_y_m.size()); ++t) Track(t);
  Groups();
  return std::move(v_);
}

void Builder::Groups() {
  std::vector<NodeGroup>& g = v_.model.groups;
  NodeGroup bases{"pier_bases", {}}, tops{"pier_tops", {}};
  for (std::size_t i = 0; i < v_.groups.pier_top_nodes.size(); ++i) {
    const std::string k = std::to_string(i + 1);
    g.push_back({"pier_" + k + "_base", v_.groups.pier_base_nodes[i]});
    g.push_back({"pier_" + k + "_top", v_.groups.pier_top_nodes[i]});
    bases.nodes.insert(bases.nodes.end(), v_.groups.pier_base_nodes[i].begin(),
                       v_.groups.pier_base_nodes[i].end());
    tops.nodes.insert(tops.nodes.end(), v_.groups.pier_top_nodes[i].begin(),
                      v_.groups.pier_top_nodes[i].end());
  }
  g.push_back(std::move(bases));
  g.push_back(std::move(tops));
  g.push_back({"slab", v_.groups.slab_nodes});
  NodeGroup rails{"rails", {}}, tracks{"tracks", {}};
  for (const RailLine& r : v_.model.rail_lines) {
    NodeGroup& to = r.name == "rail" ? rails : tracks;
    to.nodes.insert(to.nodes.end(), r.nodes.begin(), r.nodes.end());
  }
  g.push_back(std::move(rails));
  g.push_back(std::move(tracks));
}

}  // namespace

void ViaductParameters::Validate() const {
  AtLeast("n_spans", n_spans, 1);
  Positive("span_m", span_m);
  Positive("pier_height_m", pier_height_m);
  Positive("deck_width_m", deck_width_m);
  AtLeast("columns_per_frame", columns_per_frame, 1);
  if (columns_per_frame > 1) {
    Positive("column_spacing_m", column_spacing_m);
    const double outer = 0.5 * (columns_per_frame - 1) * column_spacing_m;
    if (outer > 0.5 * deck_width_m)
      Refuse("column_spacing_m",
             "column lines on the deck, (columns_per_frame - 1) column_spacing_m <= deck_width_m",
             column_spacing_m);
  }
  Positive("column_size_x_m", column_size_x_m);
  Positive("column_size_y_m", column_size_y_m);
  AtLeast("column_elements", column_elements, 1);
  Positive("longitudinal_beam_width_m", longitudinal_beam_width_m);
  Positive("longitudinal_beam_depth_m", longitudinal_beam_depth_m);
  Positive("transverse_beam_width_m", transverse_beam_width_m);
  Positive("transverse_beam_depth_m", transverse_beam_depth_m);
  Positive("slab_thickness_m", slab_thickness_m);
  AtLeast("slab_divisions_per_span", slab_divisions_per_span, 1);
  AtLeast("slab_divisions_across", slab_divisions_across, 1);
  NonNegative("edge_mass_kg_per_m", edge_mass_kg_per_m);
  CheckMaterial("concrete", concrete);
  CheckMaterial("track_concrete", track_concrete);
  CheckMaterial("steel", steel);

  Positive("rail_spacing_m", rail_spacing_m);
  Positive("ladder_beam_width_m", ladder_beam_width_m);
  Positive("ladder_beam_depth_m", ladder_beam_depth_m);
  if (ladder_beam_width_m >= rail_spacing_m)
    Refuse("ladder_beam_width_m", "a width < rail_spacing_m (the two beams apart)",
           ladder_beam_width_m);
  NonNegative("support_gap_m", support_gap_m);
  CheckSprings("support", support);
  Positive("pipe_spacing_m", pipe_spacing_m);
  Positive("pipe_diameter_m", pipe_diameter_m);
  Positive("pipe_wall_m", pipe_wall_m);
  if (2.0 * pipe_wall_m >= pipe_diameter_m)
    Refuse("pipe_wall_m", "a wall < pipe_diameter_m / 2", pipe_wall_m);
  // every ladder beam on the deck, and no two of them overlapping
  std::vector<double> beams;
  for (std::size_t t = 0; t < track_centres_y_m.size(); ++t) {
    const double yc = track_centres_y_m[t];
    const std::string field = "track_centres_y_m[" + std::to_string(t) + "]";
    if (!std::isfinite(yc)) Refuse(field, "a finite number", yc);
    if (std::fabs(yc) + 0.5 * (rail_spacing_m + ladder_beam_width_m) > 0.5 * deck_width_m)
      Refuse(field,
             "a track whose ladder beams lie on the deck, |y| <= (deck_width_m - rail_spacing_m - "
             "ladder_beam_width_m) / 2",
             yc);
    beams.push_back(yc - 0.5 * rail_spacing_m);
    beams.push_back(yc + 0.5 * rail_spacing_m);
  }
  std::sort(beams.begin(), beams.end());
  for (std::size_t k = 0; k + 1 < beams.size(); ++k)
    if (beams[k + 1] - beams[k] < ladder_beam_width_m)
      Refuse("track_centres_y_m",
             "tracks whose ladder beams do not overlap (centrelines at least ladder_beam_width_m "
             "apart)",
             beams[k + 1] - beams[k]);
  for (std::size_t g = 0; g < guards.size(); ++g) {
    const std::string field = "guards[" + std::to_string(g) + "]";
    if (!std::isfinite(guards[g].lateral_offset_m) || guards[g].lateral_offset_m == 0.0)
      Refuse(field + ".lateral_offset_m", "a nonzero offset from the track centre",
             guards[g].lateral_offset_m);
    Positive(field + ".height_m", guards[g].height_m);
    NonNegative(field + ".thickness_m", guards[g].thickness_m);
  }

  Positive("gauge_m", gauge_m);
  if (gauge_m >= rail_spacing_m)
    Refuse("gauge_m", "a gauge < rail_spacing_m (rail centrelines lie outside the gauge faces)",
           gauge_m);
  Positive("rail_area_m2", rail_area_m2);
  Positive("rail_iy_m4", rail_iy_m4);
  Positive("rail_iz_m4", rail_iz_m4);
  Positive("rail_j_m4", rail_j_m4);
  NonNegative("rail_centroid_height_m", rail_centroid_height_m);
  Positive("pad_spacing_m", pad_spacing_m);
  NonNegative("pad_thickness_m", pad_thickness_m);
  CheckSprings("pad", pad);
  if (!(damping_ratio >= 0.0 && damping_ratio < 1.0))
    Refuse("damping_ratio", "a ratio in [0, 1)", damping_ratio);
  Positive("damping_upper_frequency_hz", damping_upper_frequency_hz);
}

Viaduct BuildViaduct(const ViaductParameters& p) {
  p.Validate();
  return Builder(p).Build();
}

}  // namespace rq::structure
