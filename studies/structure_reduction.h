// studies/structure_reduction.h: a study's "reduction" and "damping" of the structure (the
// structure and the scenario study), read by one parser, and the modes and reduced
// damping they give:
//   "reduction": { "modes": N } | { "fmax_hz": F } | "none"   ("none": where allowed)
//   "damping": { "rayleigh": { "zeta": Z, "f1_hz": F1, "f2_hz": F2 } }
//            | { "modal": { "zeta": Z } }                      (modal needs a reduction)
// Rayleigh damping is zeta at f1 and f2 (modal_reduction.h's RayleighFromTwoFrequencies);
// modal damping is zeta in every kept mode. either adds to the model's own damping C.
#pragma once

#include <optional>
#include <string>

#include "core/modal/modal_analysis.h"
#include "core/modal/modal_reduction.h"
#include "core/second_order_system.h"
#include "core/structure/assembly.h"
#include "studies/io/json_reader.h"

namespace rq {

struct StructureReduction {
  enum class Kind { kModes, kFmax, kNone } kind = Kind::kFmax;
  int n_modes = 0;        // kModes: the lowest n_modes
  double fmax_hz = 30.0;  // kFmax: every mode up to fmax_hz
};

struct StructureDamping {
  enum class Kind { kNone, kRayleigh, kModal } kind = Kind::kNone;
  double zeta = 0.0;
  double f1_hz = 0.0, f2_hz = 0.0;  // kRayleigh; f1 0: the first mode's frequency
};

// what a study kind's file may leave out, and the values it then gets.
struct StructureReductionRules {
  bool reduction_required = true;  // false: an absent "reduction" is `reduction`
  bool none_allowed = false;       // "reduction": "none" (the whole model)
  StructureReduction reduction;
  StructureDamping damping;  // an absent "damping"
  // the damping keys' defaults; none: the key is required and > 0. with a default, zeta
  // and f1_hz may be 0 (f1 0: the first mode's frequency).
  std::optional<double> zeta, f1_hz, f2_hz;
};

// reads parent's "reduction"; refuses (InputError naming the file and JSON path) a number
// of modes < 1, an fmax_hz <= 0, neither, or "none" where not allowed.
StructureReduction ParseStructureReduction(JsonObject& parent,
                                           const StructureReductionRules& rules);

// reads parent's "damping"; refuses f2_hz <= f1_hz, modal damping without a reduction,
// and a damping that is neither "rayleigh" nor "modal".
StructureDamping ParseStructureDamping(JsonObject& parent, const StructureReductionRules& rules,
                                       const StructureReduction& reduction);

// the modes of a reduction (kModes or kFmax) of the assembled structure s. `path` is the
// JSON path of the reduction in `source` ("/reduction"), for the InputError of more modes
// than s has free DOFs.
// Unless quiet, a kFmax reduction that needs more than one batch of modes says so on
// stderr, batch by batch.
modal::Modes SolveStructureModes(const StructureReduction& reduction,
                                 const structure::AssembledStructure& s,
                                 const std::string& source, const std::string& path, bool quiet);

// the Rayleigh coefficients of a kRayleigh damping; f1 0 is first_mode_hz. throws InputError
// "<source>: <path>/rayleigh/f2_hz: expected more than f1 ..." when f2 <= that f1 (`path`:
// the damping's JSON path).
modal::RayleighCoefficients StructureRayleigh(const StructureDamping& damping,
                                              double first_mode_hz, const std::string& source,
                                              const std::string& path);

// the structure reduced to `modes` (q = phi eta) with `damping` added to its own damping c:
// kModal: zeta in every mode; kRayleigh: StructureRayleigh; kNone: c alone.
SecondOrderSystem ReduceStructure(const modal::Modes& modes, const StructureDamping& damping,
                                  const SparseMatrix& c, const std::string& source,
                                  const std::string& path);

}  // namespace rq
