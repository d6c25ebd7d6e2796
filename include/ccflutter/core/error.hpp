#pragma once
// Errors with context. Invalid input and I/O throw; numerical outcomes are statuses.

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ccflutter {

/// Base of every ccflutter exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One located problem in an input file: `file:line:col key.path: message`.
struct Diagnostic {
  std::string file;      ///< input file ("" when not from a file)
  int line = 0;          ///< 1-based; 0 = unknown
  int column = 0;        ///< 1-based; 0 = unknown
  std::string key_path;  ///< dotted key path, e.g. "wing.chord"
  std::string message;   ///< what is wrong and what is allowed
  std::string str() const;
};

/// Invalid input (exit code 2): every problem found, not just the first.
class InputError : public Error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  explicit InputError(Diagnostic diagnostic);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A numerical computation that could not deliver a trustworthy result.
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// File system or HDF5 failure (exit code 3).
class IoError : public Error {
 public:
  using Error::Error;
};

/// Run f(); if it throws, rethrow nested inside an Error carrying `context`.
template <class F>
decltype(auto) with_context(const std::string& context, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;  // already located; context would only repeat the location
  } catch (...) {
    std::throw_with_nested(Error(context));
  }
}

/// The message of e and of every exception nested in it, joined by ": ".
std::string describe(const std::exception& e);

}  // namespace ccflutter
