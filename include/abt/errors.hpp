#pragma once
/// The library's exceptions. Misuse of an API (a bad option, a call out of
/// order, an invalid model value) throws one of these; expected outcomes such
/// as an observation the tree has never seen are status values, not exceptions.

#include <stdexcept>
#include <string>

namespace abt {

/// A value passed to the library is out of range or malformed.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A call that the object's current state does not allow.
class LogicError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A model broke its contract at run time (for example a NaN reward).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
/// The one cold path for raising errors, so that checks stay small inline.
template <class E>
[[noreturn, gnu::cold, gnu::noinline]] void raise(const std::string& message) {
  throw E(message);
}
}  // namespace detail

}  // namespace abt
