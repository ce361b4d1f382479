#include "railquake_config.h"
#include "verification/viaduct_checks.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <memory>
#include <numbers>
#include <sstream>

#include "core/excitation/sine_wave.h"
#include "core/force_terms.h"
#include "core/modal/modal_analysis.h"
#include "core/modal/modal_reduction.h"
#include "core/modal/mode_selection.h"
#include "core/structure/assembly.h"
#include "core/types.h"
#include "core/verify.h"
#include "solvers/exact_modal.h"
#include "solvers/newmark.h"
#include "studies/io/viaduct_file.h"

namespace rq::verification {
namespace {

namespace st = structure;

// CPU seconds of this process (the machine is shared: wall time says little)
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// the mass of the parameters by hand: member volumes x densities, plus the edge masses.
// beams and columns are counted along their axes (a frame-line model: the joint volumes
// are in both the column and the beams, as the model has them).
double HandMass(const st::ViaductParameters& p) {
  const double length = p.n_spans * p.span_m, rc = p.concrete.density_kg_per_m3;
  const int frames = p.n_spans + 1, nc = p.columns_per_frame;
  double m = frames * nc * p.column_size_x_m * p.column_size_y_m * p.pier_height_m * rc;
  m += nc * length * p.longitudinal_beam_width_m * p.longitudinal_beam_depth_m * rc;
  m += frames * (nc - 1) * p.column_spacing_m * p.transverse_beam_width_m *
       p.transverse_beam_depth_m * rc;
  m += p.deck_width_m * length * p.slab_thickness_m * rc;
  m += 2.0 * length * p.edge_mass_kg_per_m;
  const double n_tracks = static_cast<double>(p.track_centres_y_m.size());
  const int n_pipes = static_cast<int>(std::floor(length / p.pipe_spacing_m + 1e-9)) + 1;
  const double d = p.pipe_diameter_m, di = d - 2.0 * p.pipe_wall_m;
  const double pipe_area = kPi * (d * d - di * di) / 4.0;
  m += n_tracks * 2.0 * length * p.ladder_beam_width_m * p.ladder_beam_depth_m *
       p.track_concrete.density_kg_per_m3;
  m += n_tracks * 2.0 * length * p.rail_area_m2 * p.steel.density_kg_per_m3;
  m += n_tracks * n_pipes * p.rail_spacing_m * pipe_area * p.steel.density_kg_per_m3;
  return m;
}

// max |A - A^T| / max |A|
double Asymmetry(const SparseMatrix& a) {
  const SparseMatrix d = a - SparseMatrix(a.transpose());
  double num = 0.0, den = 0.0;
  for (int k = 0; k < d.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(d, k); it; ++it) num = std::max(num, std::fabs(it.value()));
  for (int k = 0; k < a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(a, k); it; ++it) den = std::max(den, std::fabs(it.value()));
  return num / den;
}

// the two ends of the first-transverse-frequency band (see the header).
//   upper: omega^2 = n 12 E I_c / H^3 / (M_above + 13/35 M_col), a Rayleigh quotient;
//   lower: the columns of one frame with a transverse beam of the web alone (end
//     rotations equal, Chopra (2012) §1.3 / a slope-deflection solution):
//       k = 12 E I_c / H^3 (1 + 6 rho) / (4 + 6 rho),  rho = (I_b / L_b) / (I_c / H),
//     in series with the frame's rocking on column shortening (rigid-beam moments,
//     axial force F H / (2 s) per column): drift F H^3 / (E A_c s^2) for two columns.
void FrequencyBand(const st::ViaductParameters& p, double total_mass, double& f_upper,
                   double& f_lower) {
  const double e = p.concrete.youngs_modulus_Pa, h = p.pier_height_m;
  const int frames = p.n_spans + 1, nc = p.columns_per_frame;
  const double ic = p.column_size_x_m * std::pow(p.column_size_y_m, 3) / 12.0;
  const double ac = p.column_size_x_m * p.column_size_y_m;
  const double m_col = frames * nc * ac * h * p.concrete.density_kg_per_m3;
  const double m_eff = total_mass - m_col + 13.0 / 35.0 * m_col;
  const double k_col_fixed = 12.0 * e * ic / std::pow(h, 3);
  f_upper = std::sqrt(frames * nc * k_col_fixed / m_eff) / (2 * kPi);
  double k_frame = nc * k_col_fixed;
  if (nc >= 2) {
    const double ib = p.transverse_beam_width_m * std::pow(p.transverse_beam_depth_m, 3) / 12.0;
    const double rho = (ib / p.column_spacing_m) / (ic / h);
    k_frame = nc * k_col_fixed * (1 + 6 * rho) / (4 + 6 * rho);
    // rocking of the outer columns: lever arm the outer spacing
    const double s = (nc - 1) * p.column_spacing_m;
    const double k_rock = e * ac * s * s / std::pow(h, 3) * (nc / 2.0);
    k_frame = 1.0 / (1.0 / k_frame + 1.0 / k_rock);
  } else {
    k_frame = nc * 3.0 * e * ic / std::pow(h, 3);  // cantilevers
  }
  f_lower = std::sqrt(frames * k_frame / m_eff) / (2 * kPi);
}

}  // namespace

std::string PaperViaductFile() {
  return std::string(RAILQUAKE_SOURCE_DIR) + "/data/structures/paper_viaduct.json";
}

ViaductStudy RunViaductStudy(const st::ViaductParameters& p, const ViaductStudyOptions& opt) {
  ViaductStudy out;
  const st::Viaduct v = st::BuildViaduct(p);
  const st::AssembledStructure s = st::Assemble(v.model);
  out.n_dof = s.size();
  const int frames = p.n_spans + 1;
  out.pier = std::min(2, frames - 1);
  const int top = v.groups.pier_top_nodes[out.pier][0];
  const int eq = s.Equation(top, st::kUy);
  RQ_VERIFY(eq >= 0, "the pier top node " << top << " has no free uy");

  // masses without supports: every DOF free, so r_d is a rigid translation of all nodes
  {
    st::Model free = v.model;
    free.supports.clear();
    const st::AssembledStructure sf = st::Assemble(free);
    const Matrix r = sf.TranslationInfluence();
    for (int d = 0; d < 3; ++d) out.total_mass_kg[d] = r.col(d).dot(sf.mass * r.col(d));
  }
  out.hand_mass_kg = HandMass(p);
  out.k_asymmetry = Asymmetry(s.stiffness);
  out.m_asymmetry = Asymmetry(s.mass);

  // modes below f_max
  double t0 = CpuSeconds();
  modal::ModalOptions mo;
  mo.n_modes = 100;  // the first batch: the paper viaduct has 97 modes below 30 Hz
  mo.dof_label = [&s](int e) { return s.DofLabel(e); };
  const modal::Modes modes = modal::SolveModesBelow(s.stiffness, s.mass, opt.f_max_hz, mo);
  out.seconds_modes = CpuSeconds() - t0;
  out.n_modes = modes.size();
  out.f_max_hz = opt.f_max_hz;
  const Matrix influence = s.TranslationInfluence();
  const modal::Participation part = modal::ComputeParticipation(modes, s.mass, influence);
  out.mass_fraction = part.fraction;
  for (int i = 0; i < std::min(10, modes.size()); ++i) {
    out.mode_hz.push_back(std::sqrt(std::max(0.0, modes.omega_squared[i])) / (2 * kPi));
    out.mode_y_fraction.push_back(part.effective_mass_kg(i, 1) / part.total_mass_kg[1]);
  }
  out.transverse_mode = -1;
  for (int i = 0; i < modes.size() && out.transverse_mode < 0; ++i)
    if (part.effective_mass_kg(i, 1) > 1e-6 * part.total_mass_kg[1]) out.transverse_mode = i;
  if (out.transverse_mode < 0) {
    std::ostringstream os;
    os << "viaduct study: no mode below f_max_hz = " << opt.f_max_hz
       << " moves the viaduct transversely";
    throw InputError(os.str());
  }
  const double w_t = std::sqrt(modes.omega_squared[out.transverse_mode]);
  out.f1_transverse_hz = w_t / (2 * kPi);
  out.first_mode_mass_fraction =
      part.effective_mass_kg(out.transverse_mode, 1) / part.total_mass_kg[1];
  // the column factor 13/35 is the consistent mass's (the lumped one differs)
  out.f_rayleigh_bound_hz = out.f_portal_estimate_hz = NAN;
  if (p.mass_kind == st::MassKind::kConsistent)
    FrequencyBand(p, out.total_mass_kg[1], out.f_rayleigh_bound_hz, out.f_portal_estimate_hz);

  // damping: the ratio at the first transverse mode and at the upper frequency
  const double w_up = 2 * kPi * p.damping_upper_frequency_hz;
  if (!(w_up > w_t)) {
    std::ostringstream os;
    os << "viaduct study: damping_upper_frequency_hz = " << p.damping_upper_frequency_hz
       << " must exceed the first transverse frequency " << out.f1_transverse_hz << " Hz";
    throw InputError(os.str());
  }
  const modal::RayleighCoefficients ray =
      modal::RayleighFromTwoFrequencies(w_t, w_up, p.damping_ratio);
  out.rayleigh_a_per_s = ray.mass_per_s;
  out.rayleigh_b_s = ray.stiffness_s;

  // the input
  const excitation::SineWave wave{opt.input_amplitude_m_s2, opt.input_frequency_hz, opt.input_waves,
                                  0.0};
  wave.Validate();
  auto ug = [wave](double t) { return wave.Acceleration(t); };
  const Vector m_iota = s.mass * influence.col(1);
  const int64_t steps = std::llround(opt.duration_s / opt.dt_s);
  const int sample = std::max<int64_t>(1, std::llround(1e-2 / opt.dt_s));

  // reduced model by the exact scheme (degree 3: the sine is resolved to round-off)
  t0 = CpuSeconds();
  SecondOrderSystem red = modal::ReduceWithRayleigh(modes, ray, s.damping);
  red.AddForceTerm(std::make_shared<SupportExcitation>(-(modes.shapes.transpose() * m_iota), ug));
  ExactModalOptions eo;
  eo.degree = 3;
  ExactModal ex(eo);
  State sr = MakeState(modes.size(), 0.0, opt.dt_s);
  ex.Initialize(red, sr);
  const Vector row = modes.shapes.row(eq).transpose();
  std::vector<double> drift_modal;
  drift_modal.reserve(steps);
  for (int64_t n = 1; n <= steps; ++n) {
    ex.AdvanceTo(sr, n);
    const double t = sr.time(), g = ug(t);
    const double u = row.dot(sr.q), a = row.dot(sr.a) + g;
    drift_modal.push_back(u);
    out.peak_input_m_s2 = std::max(out.peak_input_m_s2, std::fabs(g));
    out.peak_top_m_s2 = std::max(out.peak_top_m_s2, std::fabs(a));
    out.peak_top_drift_m = std::max(out.peak_top_drift_m, std::fabs(u));
    if (n % sample == 0) {
      out.time_s.push_back(t);
      out.ground_m_s2.push_back(g);
      out.top_m_s2.push_back(a);
    }
  }
  out.seconds_modal_run = CpuSeconds() - t0;
  out.ratio = out.peak_top_m_s2 / out.peak_input_m_s2;
  const double r = opt.input_frequency_hz / out.f1_transverse_hz, z = p.damping_ratio;
  out.quasi_static_ratio = r < 1.0 ? 1.0 / (1.0 - r * r) : NAN;
  out.steady_state_ratio =
      std::sqrt((1 + std::pow(2 * z * r, 2)) / (std::pow(1 - r * r, 2) + std::pow(2 * z * r, 2)));
  out.from_rest_bound_ratio = r < 1.0 ? 1.0 / (1.0 - r) : NAN;

  // truncation: the kept modes' static residual at the node under -M iota ug'' = 1, times
  // the peak input and 1.2 (the truncated modes, above 10 x the input frequency, respond
  // quasi-statically: amplification <= 1/(1 - 0.1^2), start transients <= 0.1 of it)
  const modal::StaticCheck sc = modal::CheckStaticDeflection(s.stiffness, modes, -m_iota);
  out.truncation_bound_m = 1.2 * std::fabs(sc.full[eq] - sc.reduced[eq]) * opt.input_amplitude_m_s2;
  if (!opt.run_full_model) return out;

  // the full sparse model by Newmark's average acceleration
  t0 = CpuSeconds();
  const SparseMatrix c = ray.mass_per_s * s.mass + ray.stiffness_s * s.stiffness + s.damping;
  SecondOrderSystem full(s.mass, c, s.stiffness);
  full.AddForceTerm(std::make_shared<SupportExcitation>(-m_iota, ug));
  NewmarkOptions no = NewmarkOptions::AverageAcceleration();
  no.form = NewmarkForm::kAcceleration;
  Newmark nm(no);
  const int64_t stride = std::max<int64_t>(1, std::llround(opt.newmark_dt_s / opt.dt_s));
  const double h_full = stride * opt.dt_s;
  State sf = MakeState(s.size(), 0.0, h_full);
  nm.Initialize(full, sf);
  const int nc = p.columns_per_frame;
  const int eq_y = s.Equation(v.groups.pier_top_nodes[out.pier][nc - 1], st::kUy);
  const int eq_x = s.Equation(v.groups.pier_top_nodes[frames - 1 - out.pier][0], st::kUy);
  {
    std::vector<double> y = p.track_centres_y_m, my;
    for (double yc : y) my.push_back(-yc);
    std::sort(y.begin(), y.end());
    std::sort(my.begin(), my.end());
    out.mirror_y = true;
    for (std::size_t k = 0; k < y.size(); ++k)
      out.mirror_y = out.mirror_y && std::fabs(y[k] - my[k]) <= 1e-12 * p.deck_width_m;
    const double length = p.n_spans * p.span_m;
    auto divides = [length](double step) {
      const double n = length / step;
      return std::fabs(n - std::round(n)) <= 1e-9 * n;
    };
    out.mirror_x = divides(p.pad_spacing_m) && divides(p.pipe_spacing_m);
  }
  for (int64_t n = 1; n * stride <= steps; ++n) {
    nm.AdvanceTo(sf, n);
    const double u = sf.q[eq];
    out.newmark_peak_drift_m = std::max(out.newmark_peak_drift_m, std::fabs(u));
    out.newmark_peak_top_m_s2 =
        std::max(out.newmark_peak_top_m_s2, std::fabs(sf.a[eq] + ug(sf.time())));
    out.modal_vs_full_m = std::max(out.modal_vs_full_m, std::fabs(u - drift_modal[n * stride - 1]));
    out.mirror_y_m = std::max(out.mirror_y_m, std::fabs(u - sf.q[eq_y]));
    out.mirror_x_m = std::max(out.mirror_x_m, std::fabs(u - sf.q[eq_x]));
  }
  out.seconds_full_run = CpuSeconds() - t0;
  // Newmark's relative period error (omega h)^2 / 12 turns into a phase error omega t
  // (omega h)^2 / 12 by the end of the run, on the free part (first transverse mode) and
  // on the forced part (input frequency); each part is taken as large as twice the peak
  // drift.
  const double t_end = steps * opt.dt_s, w_in = 2 * kPi * opt.input_frequency_hz;
  auto phase = [&](double w) { return w * t_end * std::pow(w * h_full, 2) / 12.0; };
  out.newmark_bound_m = 2.0 * out.newmark_peak_drift_m * (phase(w_t) + phase(w_in));
  return out;
}

void PrintViaductFig10(std::ostream& out, const ViaductStudy& s) {
  std::ostringstream os;
  os << std::setprecision(4);
  os << "viaduct (seed §6.2, Fig. 9-10), structure alone: " << s.n_dof << " DOFs, " << s.n_modes
     << " modes below " << s.f_max_hz << " Hz (transverse mass fraction " << s.mass_fraction[1]
     << ")\n"
     << "  first transverse mode: " << s.f1_transverse_hz << " Hz (mode " << s.transverse_mode + 1
     << ", effective mass fraction " << s.first_mode_mass_fraction << ")\n"
     << "  peak input (Fig. 9) " << s.peak_input_m_s2 << " m/s^2, peak at the top of pier "
     << s.pier + 1 << " (Fig. 10) " << s.peak_top_m_s2 << " m/s^2, ratio " << s.ratio
     << " (seed: about 1.3)\n"
     << "  single-mode estimates at f / f1 = " << 1.0 / s.f1_transverse_hz
     << " Hz/Hz: quasi-static 1/(1 - r^2) = " << s.quasi_static_ratio
     << ", steady-state transmissibility " << s.steady_state_ratio
     << ", undamped from rest at most 1/(1 - r) = " << s.from_rest_bound_ratio << "\n";
  out << os.str();
}

Checks ViaductChecks(const ViaductStudy& s) {
  Checks c;
  // every check is made, whatever the study ran: one whose quantity the study could not
  // compute (the full model not run, a model that is not mirror-symmetric, a frequency
  // bound that is not finite) is not exercised and fails; kViaductCheckCount counts them
  auto add = [&c](std::string name, std::string ref, double computed, double expected, double limit,
                  bool absolute, std::string unit, bool exercised = true) {
    Check k{"viaduct", std::move(name), std::move(ref), computed, expected, limit, absolute,
            std::move(unit)};
    k.exercised = exercised;
    c.push_back(k);
  };
  const char* dirs[3] = {"x", "y", "z"};
  // the hand sum adds a few dozen terms: 1e-12 covers their round-off and the assembly's
  for (int d = 0; d < 3; ++d)
    add(std::string("total mass along ") + dirs[d] + " (no supports)",
        "hand sum of member volumes x densities + edge masses", s.total_mass_kg[d], s.hand_mass_kg,
        1e-12, false, "kg");
  // T^T K T in floating point: asymmetry of the order of the unit round-off
  add("asymmetry of K, max |K - K^T| / max |K|", "K = K^T", s.k_asymmetry, 0.0, 1e-13, true, "-");
  add("asymmetry of M, max |M - M^T| / max |M|", "M = M^T", s.m_asymmetry, 0.0, 1e-13, true, "-");
  add("transverse effective-mass fraction of the kept modes", "90 % rule (>= 0.9 of 1)",
      s.mass_fraction[1], 1.0, 0.1, false, "-");
  const double lo = s.f_portal_estimate_hz, hi = s.f_rayleigh_bound_hz;
  add("first transverse frequency in [portal estimate, Rayleigh bound]",
      "portal frame (web beam, column shortening) .. rigid-deck Rayleigh quotient",
      s.f1_transverse_hz, 0.5 * (lo + hi), (hi - lo) / (hi + lo), false, "Hz",
      std::isfinite(lo) && std::isfinite(hi));
  // the full model ran (run_full_model) and moved: the drift comparisons have a quantity
  const bool full = s.newmark_peak_drift_m > 0.0;
  add("pier-3 top drift, modal (exact scheme) vs full model (Newmark)",
      "truncation residual + Newmark period error", s.modal_vs_full_m, 0.0,
      s.truncation_bound_m + s.newmark_bound_m, true, "m", full);
  // mirrored nodes see the same arithmetic up to the order of summation
  add("pier-3 top drift, column 1 vs its mirror image (y -> -y)", "mirror symmetry",
      s.mirror_y_m, 0.0, 1e-9 * s.newmark_peak_drift_m, true, "m", full && s.mirror_y);
  add("pier-3 top drift vs its mirror pier (x -> L - x)", "mirror symmetry", s.mirror_x_m, 0.0,
      1e-9 * s.newmark_peak_drift_m, true, "m", full && s.mirror_x);
  return c;
}

Checks ViaductChecks() {
  return ViaductChecks(RunViaductStudy(ReadViaductFile(PaperViaductFile())));
}

}  // namespace rq::verification
