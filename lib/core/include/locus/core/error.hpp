// Errors of the locus library, in the three tiers of DESIGN.md.
//
//  * InputError: bad user input (a malformed expression, a negative delay, an unknown key...).
//    It names the input, where in it the problem is (character position, or file/line/key), and
//    the offending text. The command maps it to exit code 2.
//  * NumericalError: a computation that could not be carried out to the stated accuracy
//    (non-convergence, an order that cannot be computed accurately). Exit code 1.
//  * Broken internal invariants abort (LOCUS_ASSERT) and are never caught.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace locus {

/// Where in an input a problem lies. Every field is optional; `Describe` prints what is set.
struct InputLocation {
  std::string input{};  ///< name of the input: "expression", a file name, "--range"
  std::optional<std::size_t> position{};  ///< 0-based character offset inside a one-line input
  std::optional<std::size_t> line{};      ///< 1-based line in a file
  std::optional<std::size_t> column{};    ///< 1-based column in a file
  std::string key{};                      ///< the key or parameter name, for structured inputs
  std::string text{};                     ///< the offending text, as the user wrote it

  /// "expression, position 12 ('@')" / "model.toml:4:7, key 'loop.delay'".
  std::string Describe() const;
};

/// Bad input. what() is "<location>: <message>", ready to print.
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& message);
  explicit InputError(const std::string& message);  ///< when no location is meaningful
  const InputLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  InputLocation where_;
  std::string message_;
};

/// A computation that did not reach its stated accuracy.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void AssertFail(const char* expr, const char* file, int line, const char* msg);
}  // namespace detail

}  // namespace locus

/// Internal invariant: aborts with a message when broken (never for user input).
#define LOCUS_ASSERT(cond, msg) \
  ((cond) ? static_cast<void>(0) : ::locus::detail::AssertFail(#cond, __FILE__, __LINE__, msg))
