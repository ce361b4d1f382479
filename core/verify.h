// core/verify.h: always-on checks of our own invariants (MFEM_VERIFY style) and the
// error types that cross room boundaries.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace rq {

// a broken invariant: a bug of ours, not the user's.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// bad input: the user's. the message names the input path, the value and what was
// expected. the CLI turns it into exit status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// a step that failed (iteration not converged, SUNDIALS error): says when and what.
class StepFailure : public std::runtime_error {
 public:
  StepFailure(const std::string& what, double t, long long step)
      : std::runtime_error(what), time_(t), step_(step) {}
  double time() const { return time_; }
  long long step() const { return step_; }

 private:
  double time_;
  long long step_;
};

}  // namespace rq

#define RQ_VERIFY(cond, msg)                                                     \
  do {                                                                           \
    if (!(cond)) {                                                               \
      std::ostringstream rq_verify_os_;                                          \
      rq_verify_os_ << __FILE__ << ":" << __LINE__ << ": " << msg;               \
      throw ::rq::InternalError(rq_verify_os_.str());                            \
    }                                                                            \
  } while (0)
