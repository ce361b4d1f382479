// verification/bench_jacobian.h: `railquake bench jacobian`: the cost of the coupled
// Jacobian on the seed's §6.2 model (data/studies/paper_scenario.json: the car on the
// viaduct, its 31 modes and the viaduct's slots of modes, the wheel-rail contact and
// creep Jacobians). it prints CPU ns and heap allocations per call of
//   - the force terms' Jacobian triplets alone (SecondOrderSystem::AddJacobianTriplets),
//     and their forces (SecondOrderSystem::Force),
//   - Newmark's Newton matrix (the triplets, the matrix refilled, its symmetry test and
//     refactorisation; detail::SparseAlgebra::Jacobian) at two states taken in turn, so
//     that every call refactors on an unchanged pattern,
//   - whole grid steps of Newmark, IDA and CVODE (sparse, KLU) on the model, with the
//     Jacobians each formed.
// a benchmark: it prints, it asserts nothing. docs/bench.md has the figures.
#pragma once

#include <atomic>
#include <ostream>

namespace rq {

// the process's heap allocation counter, when the program has one (studies/cli/allocation_counter.cpp
// counts malloc, calloc and realloc while *on is set); null members: not counted.
struct AllocationCounter {
  std::atomic<bool>* on = nullptr;
  std::atomic<long>* count = nullptr;
};

void RunJacobianBench(std::ostream& out, bool quick, const AllocationCounter& allocations);

}  // namespace rq
