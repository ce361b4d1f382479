#include "studies/io/viaduct_file.h"

#include "core/verify.h"
#include "studies/io/json_reader.h"
#include "studies/io/limits.h"

namespace rq {
namespace {

namespace st = structure;

int Count(JsonObject& o, const std::string& key, int min) {
  const long long v = o.RequiredInteger(key);
  if (v < min || v > 100000) o.Fail(key, "an integer from " + std::to_string(min) + " to 100000");
  return static_cast<int>(v);
}

st::ViaductMaterial ReadMaterial(JsonObject o) {
  st::ViaductMaterial m;
  m.youngs_modulus_Pa = o.PositiveNumber("E_Pa");
  const double nu = o.Number("nu");
  if (!(nu > -1.0 && nu < 0.5)) o.Fail("nu", "a Poisson ratio in (-1, 0.5)");
  m.poisson_ratio = nu;
  m.density_kg_per_m3 = o.NonNegativeNumber("density_kg_per_m3", -1.0);
  if (m.density_kg_per_m3 < 0.0) o.Fail("density_kg_per_m3", "a number >= 0");
  o.Finish();
  return m;
}

// a rectangle {"width_m", "depth_m"}
void ReadRectangle(JsonObject o, double& width, double& depth) {
  width = o.PositiveNumber("width_m");
  depth = o.PositiveNumber("depth_m");
  o.Finish();
}

// every spring of a connection is required: the file says what it assumes
st::ConnectionSprings ReadSprings(JsonObject o, const std::string& k_unit,
                                  const std::string& c_unit, const std::string& roll_unit,
                                  const std::string& roll_c_unit) {
  st::ConnectionSprings s;
  s.longitudinal = o.PositiveNumber("longitudinal_" + k_unit);
  s.lateral = o.PositiveNumber("lateral_" + k_unit);
  s.vertical = o.PositiveNumber("vertical_" + k_unit);
  s.roll = o.PositiveNumber("roll_" + roll_unit);
  auto damping = [&](const std::string& key) {
    const double c = o.NonNegativeNumber(key, -1.0);
    if (c < 0.0) o.Fail(key, "a number >= 0");
    return c;
  };
  s.longitudinal_damping = damping("longitudinal_" + c_unit);
  s.lateral_damping = damping("lateral_" + c_unit);
  s.vertical_damping = damping("vertical_" + c_unit);
  s.roll_damping = damping("roll_" + roll_c_unit);
  o.Finish();
  return s;
}

}  // namespace

bool IsViaductFile(const std::string& path) {
  const nlohmann::json root = ReadJsonFile(path);
  return root.is_object() && root.contains("model") && root["model"] == "viaduct";
}

st::ViaductParameters ReadViaductFile(const std::string& path) {
  const nlohmann::json root = ReadJsonFile(path);
  JsonObject top(root, path, "");
  top.Choice("model", {"viaduct"});
  st::ViaductParameters p;
  p.mass_kind = top.Choice("mass", {"consistent", "lumped"}, "consistent") == "lumped"
                    ? st::MassKind::kLumped
                    : st::MassKind::kConsistent;
  {
    JsonObject v = top.Object("viaduct");
    p.n_spans = Count(v, "spans", 1);
    p.span_m = v.PositiveNumber("span_m");
    p.pier_height_m = v.PositiveNumber("pier_height_m");
    p.deck_width_m = v.PositiveNumber("deck_width_m");
    p.columns_per_frame = Count(v, "columns_per_frame", 1);
    p.column_spacing_m = p.columns_per_frame > 1 ? v.PositiveNumber("column_spacing_m") : 0.0;
    {
      JsonObject c = v.Object("column");
      p.column_size_x_m = c.PositiveNumber("size_x_m");
      p.column_size_y_m = c.PositiveNumber("size_y_m");
      p.column_elements = Count(c, "elements", 1);
      c.Finish();
    }
    ReadRectangle(v.Object("longitudinal_beam"), p.longitudinal_beam_width_m,
                  p.longitudinal_beam_depth_m);
    ReadRectangle(v.Object("transverse_beam"), p.transverse_beam_width_m,
                  p.transverse_beam_depth_m);
    {
      JsonObject s = v.Object("slab");
      p.slab_thickness_m = s.PositiveNumber("thickness_m");
      p.slab_divisions_per_span = Count(s, "divisions_per_span", 1);
      p.slab_divisions_across = Count(s, "divisions_across", 1);
      p.edge_mass_kg_per_m = s.NonNegativeNumber("edge_mass_kg_per_m", 0.0);
      s.Finish();
    }
    v.Finish();
  }
  {
    JsonObject m = top.Object("materials");
    p.concrete = ReadMaterial(m.Object("concrete"));
    p.track_concrete = ReadMaterial(m.Object("track_concrete"));
    p.steel = ReadMaterial(m.Object("steel"));
    m.Finish();
  }
  {
    JsonObject t = top.Object("track");
    p.track_centres_y_m = t.NumberArray("centres_y_m", -1);
    p.rail_spacing_m = t.PositiveNumber("rail_spacing_m");
    ReadRectangle(t.Object("ladder_beam"), p.ladder_beam_width_m, p.ladder_beam_depth_m);
    {
      JsonObject s = t.Object("support");
      p.support_gap_m = s.NonNegativeNumber("gap_m", -1.0);
      if (p.support_gap_m < 0.0) s.Fail("gap_m", "a number >= 0");
      p.support =
          ReadSprings(s.Object("per_metre"), "N_per_m2", "N_s_per_m2", "N_per_rad", "N_s_per_rad");
      s.Finish();
    }
    {
      JsonObject pipe = t.Object("pipes");
      p.pipe_spacing_m = pipe.PositiveNumber("spacing_m");
      p.pipe_diameter_m = pipe.PositiveNumber("d_m");
      p.pipe_wall_m = pipe.PositiveNumber("t_m");
      if (2.0 * p.pipe_wall_m >= p.pipe_diameter_m) pipe.Fail("t_m", "a wall < d_m / 2");
      pipe.Finish();
    }
    p.guards.clear();
    for (auto& g : t.ObjectArray("guards", false)) {
      st::GuardParameters gp;
      gp.lateral_offset_m = g.Number("lateral_offset_m");
      if (gp.lateral_offset_m == 0.0) g.Fail("lateral_offset_m", "a nonzero offset");
      gp.height_m = g.PositiveNumber("height_m");
      gp.thickness_m = g.NonNegativeNumber("thickness_m", 0.0);
      g.Finish();
      p.guards.push_back(gp);
    }
    t.Finish();
  }
  {
    JsonObject r = top.Object("rail");
    p.gauge_m = r.PositiveNumber("gauge_m");
    {
      JsonObject s = r.Object("section");
      p.rail_area_m2 = s.PositiveNumber("A_m2");
      p.rail_iy_m4 = s.PositiveNumber("Iy_m4");
      p.rail_iz_m4 = s.PositiveNumber("Iz_m4");
      p.rail_j_m4 = s.PositiveNumber("J_m4");
      p.rail_centroid_height_m = s.NonNegativeNumber("centroid_height_m", 0.0);
      s.Finish();
    }
    {
      JsonObject pad = r.Object("pads");
      p.pad_spacing_m = pad.PositiveNumber("spacing_m");
      p.pad_thickness_m = pad.NonNegativeNumber("thickness_m", 0.0);
      p.pad = ReadSprings(pad.Object("per_pad"), "N_per_m", "N_s_per_m", "N_m_per_rad",
                          "N_m_s_per_rad");
      pad.Finish();
    }
    r.Finish();
  }
  {
    JsonObject d = top.Object("damping");
    p.damping_ratio = d.NonNegativeNumber("ratio", -1.0);
    if (!(p.damping_ratio >= 0.0 && p.damping_ratio < 1.0)) d.Fail("ratio", "a ratio in [0, 1)");
    p.damping_upper_frequency_hz = d.PositiveNumber("upper_frequency_hz");
    d.Finish();
  }
  top.Finish();
  {
    // a lower bound of the model size before it is built (--max-model-dofs): the slab
    // stations (spans x divisions + 1) times the slab lines (divisions across + 1) and the
    // longitudinal beam lines, and the column nodes; 6 dofs per node
    const double stations = double(p.n_spans) * p.slab_divisions_per_span + 1;
    const double nodes = stations * (p.slab_divisions_across + 1 + p.columns_per_frame) +
                         (p.n_spans + 1.0) * p.columns_per_frame * p.column_elements;
    if (6 * nodes > static_cast<double>(Limits().max_model_dofs))
      RefuseBeyondLimit(path + ": /viaduct/spans",
                        "dofs (at least 6 per node of the slab, its beams and the columns: "
                        "spans, divisions_per_span, divisions_across, column elements)",
                        6 * nodes, static_cast<double>(Limits().max_model_dofs),
                        "--max-model-dofs");
    // and the track's: a rail node and a ladder-beam node (2 rails a track) at every pad and
    // every pipe along the viaduct (a spacing of 1e-300 m asks for 1e301 of them)
    const double length = p.n_spans * p.span_m;
    const double tracks = 2.0 * static_cast<double>(p.track_centres_y_m.size());
    const double pads = tracks * 2.0 * (length / p.pad_spacing_m);
    const double pipes = tracks * 2.0 * (length / p.pipe_spacing_m);
    if (6 * (nodes + pads + pipes) > static_cast<double>(Limits().max_model_dofs))
      RefuseBeyondLimit(path + (pads >= pipes ? ": /rail/pads/spacing_m" : ": /track/pipes/spacing_m"),
                        "dofs (at least 6 per node of the slab, its beams, the columns and the "
                        "track: a rail and a ladder-beam node per rail at every pad and pipe)",
                        6 * (nodes + pads + pipes), static_cast<double>(Limits().max_model_dofs),
                        "--max-model-dofs");
  }
  try {
    p.Validate();
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return p;
}

}  // namespace rq
