// solvers/integrator.h: what every time integrator offers. none of them knows about
// trains: each takes a SecondOrderSystem and a State and advances the state along
// the time grid t0 + n h.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/second_order_system.h"
#include "core/verify.h"

namespace rq {

struct IntegratorStats {
  int64_t steps = 0;            // internal steps taken (accepted)
  int64_t iterations = 0;       // nonlinear iterations summed over steps
  int64_t force_evals = 0;      // evaluations of f(t, q, v)
  int64_t jacobian_evals = 0;   // evaluations of the force Jacobian
  int64_t events = 0;           // switching events located inside a step
  int64_t rejected = 0;         // steps rejected and retried (adaptive solvers)
  int max_iterations_in_step = 0;
  double max_residual = 0.0;    // largest final unbalanced force of a step, N
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string Name() const = 0;

  // bind the system (it must outlive the integrator) and make `state` consistent:
  // sizes checked, state.a = M^-1 (f - C v - K q) at state.time().
  virtual void Initialize(const SecondOrderSystem& sys, State& state) = 0;

  // advance `state` to grid step n_target >= state.n (time state.TimeAt(n_target)).
  // throws StepFailure, leaving `state` at the last grid point reached.
  virtual void AdvanceTo(State& state, int64_t n_target) = 0;

  const IntegratorStats& stats() const { return stats_; }

 protected:
  IntegratorStats stats_;
};

}  // namespace rq
