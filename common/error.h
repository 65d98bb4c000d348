#pragma once
/// Error types shared by every shoal library.
///
/// - `InputError`: bad user input (scene file, CLI, options). The message starts with the
///   location (`scenes/a.toml:42:7: ...` or `--alpha: ...`). Tools map it to exit code 2.
/// - `NumericalError`: the numbers went wrong (singular system, NaN, divergence, solver not
///   converged). The message says what happened and what to change. Exit code 3.
/// - `SHOAL_CHECK(cond) << values`: a broken invariant, i.e. a bug. Aborts with file:line.

#include <sstream>
#include <stdexcept>
#include <string>

namespace shoal {

/// Where a value came from in a source text (1-based line and column; 0 = unknown).
struct SourceLocation {
  std::string file;  ///< path as the user gave it, or a pseudo-name like "--alpha"
  int line = 0;
  int column = 0;
  /// "file:line:col", "file:line", or "file" depending on what is known.
  std::string ToString() const;
};

/// Bad input. `what()` starts with the location when one is given.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(const SourceLocation& where, const std::string& message)
      : std::runtime_error(where.ToString() + ": " + message) {}
};

/// A numerical failure (singular matrix, NaN, divergence, no convergence).
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

namespace internal {
/// Collects a message with operator<< and aborts in its destructor.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition);
  [[noreturn]] ~CheckFailure();
  template <typename T>
  CheckFailure& operator<<(const T& value) {
    stream_ << value;
    return *this;
  }

 private:
  std::ostringstream stream_;
};
}  // namespace internal

}  // namespace shoal

/// Aborts with file:line and the streamed values when `cond` is false (a bug, not bad input).
#define SHOAL_CHECK(cond) \
  if (cond) {             \
  } else                  \
    ::shoal::internal::CheckFailure(__FILE__, __LINE__, #cond)
