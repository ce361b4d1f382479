// studies/structure_reduction.cpp: the one reader of a study's "reduction" and "damping".
#include "studies/structure_reduction.h"

#include <algorithm>
#include <iostream>
#include <numbers>
#include <sstream>

#include "core/modal/mode_selection.h"
#include "core/verify.h"

namespace rq {
namespace {

// a damping key: with a default, >= 0 (or > 0, `positive`); without, required and > 0.
double DampingValue(JsonObject& o, const std::string& key, const std::optional<double>& fallback,
                    bool positive) {
  if (!fallback) return o.PositiveNumber(key);
  return positive ? o.PositiveNumber(key, *fallback) : o.NonNegativeNumber(key, *fallback);
}

}  // namespace

StructureReduction ParseStructureReduction(JsonObject& parent,
                                           const StructureReductionRules& rules) {
  StructureReduction out = rules.reduction;
  if (rules.none_allowed && parent.IsString("reduction")) {
    parent.Choice("reduction", {"none"});
    out.kind = StructureReduction::Kind::kNone;
    return out;
  }
  std::optional<JsonObject> r;
  if (rules.reduction_required) {
    r = parent.Object("reduction");
  } else {
    r = parent.OptionalObject("reduction");
    if (!r) return out;
  }
  if (r->Has("modes")) {
    const long long n = r->RequiredInteger("modes");
    if (n < 1) r->Fail("modes", "a number of modes >= 1");
    out.kind = StructureReduction::Kind::kModes;
    out.n_modes = static_cast<int>(n);
  } else if (r->Has("fmax_hz")) {
    out.kind = StructureReduction::Kind::kFmax;
    out.fmax_hz = r->PositiveNumber("fmax_hz");
  } else {
    r->Fail("modes", std::string("\"modes\": N or \"fmax_hz\": F") +
                         (rules.none_allowed ? " (or \"reduction\": \"none\")" : ""));
  }
  r->Finish();
  return out;
}

StructureDamping ParseStructureDamping(JsonObject& parent, const StructureReductionRules& rules,
                                       const StructureReduction& reduction) {
  StructureDamping out = rules.damping;
  auto d = parent.OptionalObject("damping");
  if (!d) return out;
  if (auto ray = d->OptionalObject("rayleigh")) {
    out.kind = StructureDamping::Kind::kRayleigh;
    out.zeta = DampingValue(*ray, "zeta", rules.zeta, false);
    out.f1_hz = DampingValue(*ray, "f1_hz", rules.f1_hz, false);
    out.f2_hz = DampingValue(*ray, "f2_hz", rules.f2_hz, true);
    if (out.f1_hz > 0.0 && !(out.f2_hz > out.f1_hz)) {
      ray->Fail("f2_hz", "a frequency above f1_hz (" + std::to_string(out.f1_hz) + " Hz)");
    }
    ray->Finish();
  } else if (auto mod = d->OptionalObject("modal")) {
    out.kind = StructureDamping::Kind::kModal;
    out.zeta = DampingValue(*mod, "zeta", rules.zeta, false);
    mod->Finish();
    if (reduction.kind == StructureReduction::Kind::kNone)
      d->Fail("modal", "\"rayleigh\" damping (modal damping needs a modal reduction)");
  } else {
    d->Fail("rayleigh", "\"rayleigh\": {zeta, f1_hz, f2_hz} or \"modal\": {zeta}");
  }
  d->Finish();
  return out;
}

modal::Modes SolveStructureModes(const StructureReduction& reduction,
                                 const structure::AssembledStructure& s,
                                 const std::string& source, const std::string& path, bool quiet) {
  RQ_VERIFY(reduction.kind != StructureReduction::Kind::kNone, "no modes for \"reduction\": \"none\"");
  modal::ModalOptions o;
  o.dof_label = [&s](int eq) { return s.DofLabel(eq); };
  if (reduction.kind == StructureReduction::Kind::kModes) {
    if (reduction.n_modes > s.size()) {
      std::ostringstream os;
      os << source << ": " << path << "/modes: expected at most " << s.size()
         << " (the free DOFs), got " << reduction.n_modes;
      throw InputError(os.str());
    }
    o.n_modes = reduction.n_modes;
  } else {
    o.n_modes = std::min(20, s.size());
    if (!quiet)
      o.on_next_batch = [&reduction](int found, double highest_hz) {
        std::cerr << "railquake: modes: " << found << " found, the highest at " << highest_hz
                  << " Hz, below fmax_hz = " << reduction.fmax_hz << ": solving for " << 2 * found
                  << " ...\n";
      };
  }
  // the modal analysis knows neither the file nor the path of the reduction it serves
  try {
    if (reduction.kind == StructureReduction::Kind::kModes) return modal::SolveModes(s.stiffness, s.mass, o);
    return modal::SolveModesBelow(s.stiffness, s.mass, reduction.fmax_hz, o);
  } catch (const InputError& e) {
    throw InputError(source + ": " + path + ": " + e.what());
  }
}

modal::RayleighCoefficients StructureRayleigh(const StructureDamping& damping,
                                              double first_mode_hz, const std::string& source,
                                              const std::string& path) {
  const double f1 = damping.f1_hz > 0.0 ? damping.f1_hz : first_mode_hz;
  if (!(damping.f2_hz > f1)) {
    throw InputError(source + ": " + path + "/rayleigh/f2_hz: expected more than f1 (" +
                     std::to_string(f1) + " Hz), got " + std::to_string(damping.f2_hz));
  }
  return modal::RayleighFromTwoFrequencies(2 * std::numbers::pi * f1,
                                           2 * std::numbers::pi * damping.f2_hz, damping.zeta);
}

SecondOrderSystem ReduceStructure(const modal::Modes& modes, const StructureDamping& damping,
                                  const SparseMatrix& c, const std::string& source,
                                  const std::string& path) {
  if (damping.kind == StructureDamping::Kind::kModal)
    return modal::ReduceWithModalDamping(modes, Vector::Constant(modes.size(), damping.zeta), c);
  modal::RayleighCoefficients ab;  // kNone: c alone
  if (damping.kind == StructureDamping::Kind::kRayleigh)
    ab = StructureRayleigh(damping, modes.frequency_hz()[0], source, path);
  return modal::ReduceWithRayleigh(modes, ab, c);
}

}  // namespace rq
