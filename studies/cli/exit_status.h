#pragma once
// the command line's last word: an exception that left a command, as the message on stderr
// and the exit status (docs/limits.md): 2 a refusal of the input (with the file it came
// from), 3 a failed step, 128 + N a stop by signal N, 1 an internal error (a bug of ours).

#include <exception>
#include <ostream>
#include <string>

namespace rq {

// writes the message for `error` to `err` and returns the exit status. `input` is the
// command's input file ("" when it has none): it prefixes a refusal that names no file,
// and the file-system, JSON and memory errors, which know nothing of it.
int ExitStatusFor(std::exception_ptr error, const std::string& input, std::ostream& err);

}  // namespace rq
