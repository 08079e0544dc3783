// Lexer of transfer-function expressions (private to the library; see locus/model/expression.hpp).
//
// Tokens: numbers (every C++ floating-literal form, no suffix, read with std::from_chars),
// names ([A-Za-z_][A-Za-z0-9_]*), the operators + - * / ^ and parentheses. Whitespace separates
// tokens and is otherwise ignored. Positions are 0-based byte offsets into the input.
//
// A number is scanned as a C++ preprocessing number: the longest run of digits, letters, '_',
// '.', and a sign right after e, E, p or P. The whole run must be one literal, so "1e", "1..2",
// "2s", "1f" and "0x1.8" (a hex float needs its p exponent) are errors naming the run, never a
// number followed by something else. Values that overflow (1e999) or underflow to zero
// (1e-400) are refused; subnormal values are kept.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace locus::detail {

enum class TokenKind { kNumber, kName, kPlus, kMinus, kStar, kSlash, kCaret, kOpen, kClose, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::size_t position = 0;  ///< 0-based offset of the first character
  std::string_view text;     ///< as written (empty for kEnd)
  double value = 0.0;        ///< kNumber only: the finite value
};

class ExpressionLexer {
 public:
  /// Errors are InputErrors whose location names `input_name`.
  ExpressionLexer(std::string_view input, const std::string& input_name);

  /// The next token without consuming it.
  const Token& Peek();
  /// Consumes and returns the next token.
  Token Next();

  std::string_view input() const { return input_; }

  /// Throws InputError{input_name, position, text}: message.
  [[noreturn]] void Fail(std::size_t position, std::string_view text,
                         const std::string& message) const;

 private:
  Token Scan();
  Token ScanNumber(std::size_t start);
  [[noreturn]] void FailCharacter(std::size_t start) const;

  std::string_view input_;
  const std::string& input_name_;
  std::size_t cursor_ = 0;
  Token peeked_;
  bool has_peeked_ = false;
};

}  // namespace locus::detail
