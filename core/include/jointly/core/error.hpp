#pragma once

#include <stdexcept>
#include <string>

namespace jointly {

// A problem with what the user gave us (a file, a key, a value). The message is one line that
// names the problem; the CLI prints it and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An input problem already reported, by this process or another of the same run (on MPI islands
// rank 0 says once why a resume is refused): the CLI exits with status 2 and prints nothing.
class InputErrorReportedElsewhere : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace jointly
