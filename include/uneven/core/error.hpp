#pragma once
/// Error types shared by every module.
///
/// Three levels (STYLE.md "Errors"): assertions for bugs, `InputError` for bad user input (a user
/// reads the message: it names the input, the value and what was expected), and status values for
/// algorithm outcomes, which never throw.
#include <stdexcept>
#include <string>

namespace uneven {

/// Bad user input: a file, key or value the user supplied. The CLI maps it to exit status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run that could not complete for a reason outside the input (I/O failure, full disk).
/// The CLI maps it to exit status 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uneven
