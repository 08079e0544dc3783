#include "expression_lexer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include "locus/core/error.hpp"

namespace locus::detail {
namespace {

bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}
bool IsHexDigit(char c) {
  return IsDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}
bool IsLetter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

std::size_t CountWhile(std::string_view s, std::size_t i, bool (*pred)(char)) {
  std::size_t n = 0;
  while (i + n < s.size() && pred(s[i + n])) ++n;
  return n;
}

// Length of the UTF-8 sequence that starts with byte `c` (1 for ASCII and stray bytes).
std::size_t Utf8Length(unsigned char c) {
  if (c >= 0xF0 && c < 0xF8) return 4;
  if (c >= 0xE0) return 3;
  if (c >= 0xC0) return 2;
  return 1;
}

// Why a scanned number run is not one literal, given where the valid part stops.
std::string WhyMalformed(std::string_view run, std::size_t stop, bool in_exponent) {
  const char c = run[stop];
  if (c == '.') {
    return in_exponent ? "the exponent of a number must be an integer"
                       : "a number has at most one decimal point";
  }
  const std::string_view rest = run.substr(stop);
  if (rest.size() == 1 && (c == 'f' || c == 'F' || c == 'l' || c == 'L')) {
    return "number suffixes (f, l) are not accepted";
  }
  if (IsLetter(c)) {
    return "a number directly followed by '" + std::string(rest) +
           "': implicit multiplication is not accepted, write " + std::string(run.substr(0, stop)) +
           "*" + std::string(rest);
  }
  return "malformed number";
}

}  // namespace

ExpressionLexer::ExpressionLexer(std::string_view input, const std::string& input_name)
    : input_(input), input_name_(input_name) {}

const Token& ExpressionLexer::Peek() {
  if (!has_peeked_) {
    peeked_ = Scan();
    has_peeked_ = true;
  }
  return peeked_;
}

Token ExpressionLexer::Next() {
  Peek();
  has_peeked_ = false;
  return peeked_;
}

void ExpressionLexer::Fail(std::size_t position, std::string_view text,
                           const std::string& message) const {
  InputLocation where;
  where.input = input_name_;
  where.position = position;
  where.text = std::string(text);
  throw InputError(std::move(where), message);
}

Token ExpressionLexer::Scan() {
  cursor_ += CountWhile(input_, cursor_, IsSpace);
  Token t;
  t.position = cursor_;
  if (cursor_ >= input_.size()) return t;  // kEnd
  const char c = input_[cursor_];
  if (IsDigit(c) || c == '.') return ScanNumber(cursor_);
  if (IsLetter(c)) {
    const std::size_t n =
        1 + CountWhile(input_, cursor_ + 1, [](char d) { return IsLetter(d) || IsDigit(d); });
    t.kind = TokenKind::kName;
    t.text = input_.substr(cursor_, n);
    cursor_ += n;
    return t;
  }
  switch (c) {
    case '+':
      t.kind = TokenKind::kPlus;
      break;
    case '-':
      t.kind = TokenKind::kMinus;
      break;
    case '*':
      t.kind = TokenKind::kStar;
      break;
    case '/':
      t.kind = TokenKind::kSlash;
      break;
    case '^':
      t.kind = TokenKind::kCaret;
      break;
    case '(':
      t.kind = TokenKind::kOpen;
      break;
    case ')':
      t.kind = TokenKind::kClose;
      break;
    default:
      FailCharacter(cursor_);
  }
  t.text = input_.substr(cursor_, 1);
  ++cursor_;
  return t;
}

void ExpressionLexer::FailCharacter(std::size_t start) const {
  const auto lead = static_cast<unsigned char>(input_[start]);
  const std::size_t n = std::min(Utf8Length(lead), input_.size() - start);
  const std::string_view ch = input_.substr(start, n);
  std::string hint;
  if (ch == "\u2212" || ch == "\u2013") {
    hint = ": a typographic minus or dash, write '-'";
  } else if (ch == "\u00d7" || ch == "\u00b7" || ch == "\u22c5") {
    hint = ": a typographic multiplication sign, write '*'";
  } else if (ch == "\u00b2" || ch == "\u00b3") {
    hint = ": a superscript power, write ^2 or ^3";
  } else if (ch == ",") {
    hint = ": the decimal point is '.', and there are no argument lists";
  } else if (ch == "[" || ch == "]" || ch == "{" || ch == "}") {
    hint = ": group with parentheses ( )";
  } else if (lead >= 0x80) {
    hint = ": names and operators are ASCII";
  }
  Fail(start, ch,
       "unexpected character" + hint +
           " (expected a number, s, a parameter name, exp(...), + - * / ^ or parentheses)");
}

Token ExpressionLexer::ScanNumber(std::size_t start) {
  // The preprocessing-number run.
  std::size_t end = start;
  while (end < input_.size()) {
    const char c = input_[end];
    if (IsLetter(c) || IsDigit(c) || c == '.') {
      ++end;
    } else if ((c == '+' || c == '-') && end > start &&
               (input_[end - 1] == 'e' || input_[end - 1] == 'E' || input_[end - 1] == 'p' ||
                input_[end - 1] == 'P')) {
      ++end;
    } else {
      break;
    }
  }
  const std::string_view run = input_.substr(start, end - start);

  // Validate it against the C++ floating-literal grammar (and hex integers, 0x10).
  const bool hex = run.size() >= 2 && run[0] == '0' && (run[1] == 'x' || run[1] == 'X');
  bool (*mantissa_digit)(char) = hex ? IsHexDigit : IsDigit;
  std::size_t i = hex ? 2 : 0;
  const std::size_t whole = CountWhile(run, i, mantissa_digit);
  i += whole;
  bool point = false;
  std::size_t fraction = 0;
  if (i < run.size() && run[i] == '.') {
    point = true;
    ++i;
    fraction = CountWhile(run, i, mantissa_digit);
    i += fraction;
  }
  if (whole + fraction == 0) {
    Fail(start, run,
         hex ? "a hexadecimal number needs hex digits after 0x (0x1.8p1)"
             : "a number needs at least one digit ('.' alone is not a number)");
  }
  bool in_exponent = false;
  const char exp_lower = hex ? 'p' : 'e';
  const char exp_upper = hex ? 'P' : 'E';
  if (i < run.size() && (run[i] == exp_lower || run[i] == exp_upper)) {
    in_exponent = true;
    const std::size_t letter = i;
    ++i;
    if (i < run.size() && (run[i] == '+' || run[i] == '-')) ++i;
    const std::size_t digits = CountWhile(run, i, IsDigit);
    if (digits == 0) {
      Fail(start, run,
           "the exponent '" + std::string(run.substr(letter)) +
               "' of a number has no digits (write " + std::string(run.substr(0, letter)) +
               run[letter] + "3, for example)");
    }
    i += digits;
  } else if (hex && point) {
    Fail(start, run,
         "a hexadecimal floating literal needs a binary exponent p (0x1.8p1 = 3), as in C++");
  }
  if (i < run.size()) Fail(start, run, WhyMalformed(run, i, in_exponent));

  double value = 0.0;
  const std::string_view digits = hex ? run.substr(2) : run;
  const auto fmt = hex ? std::chars_format::hex : std::chars_format::general;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, fmt);
  if (ec == std::errc::result_out_of_range) {
    // from_chars does not say which way; strtod does (its result is only used for that).
    const std::string copy(run);
    const double rough = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(rough)) {
      Fail(start, run,
           "the number overflows double precision (the largest double is about 1.8e308)");
    }
    Fail(start, run,
         "the number underflows to zero in double precision (the smallest positive double is about "
         "4.9e-324); write 0 "
         "if zero is meant");
  }
  LOCUS_ASSERT(ec == std::errc() && ptr == digits.data() + digits.size(),
               "validated number literal not fully read by from_chars");
  LOCUS_ASSERT(std::isfinite(value), "from_chars returned a non-finite value without an error");
  cursor_ = end;
  Token t;
  t.kind = TokenKind::kNumber;
  t.position = start;
  t.text = run;
  t.value = value;
  return t;
}

}  // namespace locus::detail
