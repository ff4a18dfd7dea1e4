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

}  // namespace jointly
