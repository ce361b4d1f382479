// verification/bench_sdof.h: `railquake bench`: ns per step of every method on the
// seed's §6.1 problem with contact (a benchmark, not a test: it prints, it asserts
// nothing).
#pragma once

#include <ostream>

namespace rq {
void RunSdofBenchmark(std::ostream& out, bool quick);
}
