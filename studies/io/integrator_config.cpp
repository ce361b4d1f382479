#include "studies/io/integrator_config.h"

#include "studies/io/limits.h"

namespace rq {

bool IntegratorConfig::fixed_grid() const {
  if (method == "cvode") return cvode.fixed_step;
  if (method == "ida") return ida.fixed_step;
  return true;
}

std::string IntegratorConfig::Label() const {
  if (method == "exact")
    return "exact-m" + std::to_string(exact.degree) + (exact.compensated ? "" : "-plain") +
           (exact.locate_events ? "" : "-nolocate");
  if (method == "newmark") {
    std::string s = "newmark-" + ToString(newmark.form);
    if (newmark.alpha != 0.0) s += "-hht";
    else if (newmark.beta != 0.25 || newmark.gamma != 0.5) s += "-b" + std::to_string(newmark.beta).substr(0, 6);
    return s;
  }
  if (method == "cvode") {
    std::string s = cvode.adams ? "cvode-adams" : "cvode-bdf";
    if (cvode.sparse) s += "-sparse";
    if (cvode.fixed_step) s += "-fixed";
    return s;
  }
  std::string s = "ida";
  if (ida.sparse) s += "-sparse";
  if (ida.fixed_step) s += "-fixed";
  return s;
}

IntegratorConfig ParseIntegratorConfig(JsonObject& obj) {
  IntegratorConfig c;
  c.method = obj.Choice("method", {"exact", "newmark", "cvode", "ida"});
  auto wrap = [&](auto&& validate) {
    try {
      validate();
    } catch (const InputError& e) {
      throw InputError(obj.Where() + ": " + e.what());
    }
  };
  if (c.method == "exact") {
    c.dt_s = obj.PositiveNumber("dt_s");
    const long long degree = obj.Integer("degree", 1);
    if (degree < 0 || degree > 3) obj.Fail("degree", "0, 1, 2 or 3");
    c.exact.degree = static_cast<int>(degree);
    c.exact.force_rtol = obj.NonNegativeNumber("force_rtol", c.exact.force_rtol);
    c.exact.force_atol = obj.NonNegativeNumber("force_atol", c.exact.force_atol);
    const long long it = obj.Integer("max_iterations", c.exact.max_iterations);
    if (it < 1 || it > 100000) obj.Fail("max_iterations", "an integer from 1 to 100000");
    c.exact.max_iterations = static_cast<int>(it);
    c.exact.locate_events = obj.Bool("locate_events", c.exact.locate_events);
    const long long sub = obj.Integer("max_subdivisions", c.exact.max_subdivisions);
    if (sub < 0 || sub > 40) obj.Fail("max_subdivisions", "an integer from 0 to 40");
    c.exact.max_subdivisions = static_cast<int>(sub);
    const long long after = obj.Integer("subdivide_after", c.exact.subdivide_after);
    if (after < 1 || after > 100000) obj.Fail("subdivide_after", "an integer from 1 to 100000");
    c.exact.subdivide_after = static_cast<int>(after);
    const long long ait = obj.Integer("aitken_after", c.exact.aitken_after);
    if (ait < 0 || ait > 100000) obj.Fail("aitken_after", "an integer from 0 to 100000 (0: never)");
    c.exact.aitken_after = static_cast<int>(ait);
    c.exact.compensated = obj.Bool("compensated", c.exact.compensated);
    // a mode whose h (|c| + omega) is beyond the cap is refused when the run starts
    c.exact.max_step_rho = Limits().max_modal_rho;
    c.exact.dt_key = obj.PathOf("dt_s");
    wrap([&] { c.exact.Validate(); });
  } else if (c.method == "newmark") {
    c.dt_s = obj.PositiveNumber("dt_s");
    const std::string preset = obj.Choice(
        "preset", {"average_acceleration", "linear_acceleration", "hht"}, "average_acceleration");
    if (preset == "linear_acceleration") c.newmark = NewmarkOptions::LinearAcceleration();
    if (preset == "hht") {
      const double alpha = obj.Number("alpha", -0.05);
      if (!(alpha >= -1.0 / 3.0 && alpha <= 0.0)) obj.Fail("alpha", "a number in [-1/3, 0]");
      c.newmark = NewmarkOptions::HHT(alpha);
    } else {
      c.newmark.alpha = obj.Number("alpha", c.newmark.alpha);
      if (!(c.newmark.alpha >= -1.0 / 3.0 && c.newmark.alpha <= 0.0))
        obj.Fail("alpha", "a number in [-1/3, 0]");
    }
    c.newmark.beta = obj.PositiveNumber("beta", c.newmark.beta);
    c.newmark.gamma = obj.PositiveNumber("gamma", c.newmark.gamma);
    c.newmark.form =
        NewmarkFormFromString(obj.Choice("form", {"total", "incremental", "acceleration"},
                                        ToString(c.newmark.form)));
    c.newmark.force_rtol = obj.NonNegativeNumber("force_rtol", c.newmark.force_rtol);
    c.newmark.force_atol = obj.NonNegativeNumber("force_atol", c.newmark.force_atol);
    const long long it = obj.Integer("max_iterations", c.newmark.max_iterations);
    if (it < 1 || it > 100000) obj.Fail("max_iterations", "an integer from 1 to 100000");
    c.newmark.max_iterations = static_cast<int>(it);
    wrap([&] { c.newmark.Validate(); });
  } else {
    const bool cv = c.method == "cvode";
    if (cv) c.cvode.adams = obj.Choice("variant", {"bdf", "adams"}, "bdf") == "adams";
    const bool sparse = obj.Choice("linear_solver", {"dense", "sparse"}, "dense") == "sparse";
    const double rtol = obj.PositiveNumber("rtol", cv ? c.cvode.rtol : c.ida.rtol);
    const double atol = obj.PositiveNumber("atol", cv ? c.cvode.atol : c.ida.atol);
    const bool fixed = obj.Bool("fixed_step", false);
    const double max_step = obj.NonNegativeNumber("max_step_s", 0.0);
    const long long order = obj.Integer("max_order", 0);
    if (order < 0 || order > (cv && c.cvode.adams ? 12 : 5))
      obj.Fail("max_order", cv && c.cvode.adams ? "an integer from 0 (default) to 12"
                                                : "an integer from 0 (default) to 5");
    const long long max_steps = obj.Integer("max_num_steps", 100000000);
    if (max_steps < 1) obj.Fail("max_num_steps", "an integer >= 1");
    if (fixed) {
      c.dt_s = obj.PositiveNumber("dt_s");
    } else if (obj.Has("dt_s")) {
      obj.Fail("dt_s", "no dt_s for an adaptive run (set \"fixed_step\": true to hold dt_s, "
                       "or \"max_step_s\" to bound the adaptive step)");
    }
    // CvodeOptions and IdaOptions share these fields
    auto common = [&](auto& o) {
      o.sparse = sparse;
      o.rtol = rtol;
      o.atol = atol;
      o.fixed_step = fixed;
      o.max_step_s = max_step;
      o.max_order = static_cast<int>(order);
      o.max_num_steps = static_cast<long>(max_steps);
    };
    if (cv) common(c.cvode);
    else common(c.ida);
  }
  obj.Finish();
  return c;
}

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& config) {
  if (config.method == "exact") return std::make_unique<ExactModal>(config.exact);
  if (config.method == "newmark") return std::make_unique<Newmark>(config.newmark);
  if (config.method == "cvode") return std::make_unique<Cvode>(config.cvode);
  if (config.method == "ida") return std::make_unique<Ida>(config.ida);
  throw InputError("integrator.method: unknown method \"" + config.method + "\"");
}

}  // namespace rq
