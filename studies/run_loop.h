// studies/run_loop.h: drives an integrator along the grid and hands every output
// sample to a callback, in chunks small enough for the progress bar to move.
#pragma once

#include <functional>

#include "solvers/integrator.h"
#include "studies/progress.h"

namespace rq {

// advances `state` from its step to n_end, calling on_sample(state) at the start and
// every `stride` grid steps (and at n_end). StepFailure propagates after the samples
// reached so far were delivered.
void RunOnGrid(Integrator& integrator, State& state, int64_t n_end, int64_t stride,
               const std::function<void(const State&)>& on_sample, Progress* progress);

// n such that n * dt = t within 1e-9 relative, or throws InputError naming `what`.
int64_t WholeSteps(double t_s, double dt_s, const std::string& what);

}  // namespace rq
