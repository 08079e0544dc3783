// Recursive-descent parser of transfer-function expressions (grammar in
// locus/model/expression.hpp).
//
// Every sub-expression evaluates to a rational function with one input delay, N/D exp(-T s).
// Arithmetic is the plain one, with no cancellation of common factors (TransferFunction::Minimal
// does that, on request):
//   (N1/D1) * (N2/D2) = N1 N2 / (D1 D2),            delays add
//   (N1/D1) / (N2/D2) = N1 D2 / (D1 N2),            N2 != 0, the divisor has no delay
//   (N1/D1) + (N2/D2) = (N1 D2 + N2 D1) / (D1 D2),  or (N1 + N2) / D when D1 == D2 exactly;
//                                                   equal delays (within tol::kDelayMatch,
//                                                   the left one kept; an identically zero
//                                                   term takes the other's delay)
//   (N/D)^k = N^k / D^k, (N/D)^-k = D^k / N^k,      delay times k (k < 0 needs no delay)
//
// Limits: |k| <= kMaxExponent, and no numerator or denominator may exceed degree kMaxDegree;
// every coefficient must stay finite and no denominator may underflow to zero; parentheses,
// exp(...) and unary signs nest at most kMaxNesting deep (the parser is the only recursive walk
// of an expression: it evaluates as it goes and builds no tree).
#include "locus/model/expression.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

#include "expression_lexer.hpp"
#include "locus/core/error.hpp"
#include "locus/core/limits.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

using detail::ExpressionLexer;
using detail::Token;
using detail::TokenKind;

/// Largest |k| accepted in p^k.
constexpr long long kMaxExponent = 1000;
/// Largest degree of any numerator or denominator, intermediate or final.
constexpr int kMaxDegree = 1000;
/// Deepest nesting of parentheses, exp(...) and unary signs: the parser recurses once per level
/// (a few hundred bytes of stack each, several times that under sanitizers), so the limit keeps
/// hostile input from overflowing the stack. No transfer function needs more than a few dozen.
constexpr int kMaxNesting = 200;

/// A sub-expression: N/D exp(-delay s), and the span of input it came from.
struct Value {
  Polynomial num;
  Polynomial den = Polynomial::Constant(1.0);
  double delay_s = 0.0;
  std::size_t begin = 0;
  std::size_t end = 0;
};

bool StartsOperand(TokenKind k) {
  return k == TokenKind::kNumber || k == TokenKind::kName || k == TokenKind::kOpen;
}

bool AllFinite(const Polynomial& p) {
  for (double a : p.Ascending()) {
    if (!std::isfinite(a)) return false;
  }
  return true;
}

// Shortest text that reads back as x.
std::string Shortest(double x) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  LOCUS_ASSERT(ec == std::errc(), "to_chars of a double into 32 characters");
  return std::string(buf, ptr);
}

std::string Seconds(double t) {
  return Shortest(t) + " s";
}

bool SameDelay(double a, double b) {
  return std::abs(a - b) <= tol::kDelayMatch * std::max(std::abs(a), std::abs(b));
}

class Parser {
 public:
  Parser(std::string_view text, const Parameters& parameters, const std::string& input_name)
      : lexer_(text, input_name), parameters_(parameters), input_name_(input_name) {}

  TransferFunction Parse() {
    CheckParameters();
    if (lexer_.Peek().kind == TokenKind::kEnd) {
      Fail(0, "",
           "empty expression: expected a transfer function of s, for example 1/(s+1) or "
           "0.77*exp(-0.5*s)/s");
    }
    Value v = ParseSum();
    ExpectAfterOperand(TokenKind::kEnd, nullptr);
    return TransferFunction(std::move(v.num), std::move(v.den), v.delay_s);
  }

 private:
  [[noreturn]] void Fail(std::size_t position, std::string_view text,
                         const std::string& message) const {
    lexer_.Fail(position, text, message);
  }
  [[noreturn]] void Fail(const Value& v, const std::string& message) const {
    lexer_.Fail(v.begin, Text(v), message);
  }
  std::string_view Text(const Value& v) const {
    return lexer_.input().substr(v.begin, v.end - v.begin);
  }

  void CheckParameters() const {
    for (const char* reserved : {"s", "exp"}) {
      if (parameters_.count(reserved) != 0) {
        InputLocation where;
        where.input = input_name_;
        where.key = reserved;
        throw InputError(std::move(where),
                         std::string("'") + reserved +
                             "' cannot be a parameter name: it is reserved (s is the Laplace "
                             "variable, exp the delay factor)");
      }
    }
  }

  // One level of nesting, opened at `t` (a '(', an exp or a sign) for the lifetime of the guard.
  class Nest {
   public:
    Nest(Parser& p, const Token& t) : p_(p) {
      if (++p_.depth_ > kMaxNesting) {
        p_.Fail(t.position, t.text,
                "nesting deeper than " + std::to_string(kMaxNesting) + " levels at column " +
                    std::to_string(t.position + 1) +
                    " (parentheses, exp(...) and signs): simplify the expression");
      }
    }
    ~Nest() { --p_.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;

   private:
    Parser& p_;
  };

  Token Consume() {
    last_ = lexer_.Next();
    has_last_ = true;
    return last_;
  }

  // After a complete operand: the token must be `expected` (')' or the end). `open` is the
  // parenthesis being closed, if any.
  void ExpectAfterOperand(TokenKind expected, const Token* open) {
    const Token& t = lexer_.Peek();
    if (t.kind == expected) return;
    if (t.kind == TokenKind::kEnd) {
      Fail(open->position, open->text,
           "unbalanced parentheses: this '(' is never closed (expected ')' before the end of "
           "the expression)");
    }
    if (t.kind == TokenKind::kClose) {
      Fail(t.position, t.text, "unbalanced parentheses: this ')' has no matching '('");
    }
    if (t.kind == TokenKind::kCaret) {
      Fail(t.position, t.text,
           "a power cannot be raised again (a^2^3 is ambiguous): write (a^2)^3 or a^6");
    }
    if (StartsOperand(t.kind)) {
      Fail(t.position, t.text,
           "expected an operator (+ - * /) before '" + std::string(t.text) +
               "': implicit multiplication is not accepted, write '*'");
    }
    Fail(t.position, t.text, "unexpected '" + std::string(t.text) + "'");
  }

  // An operand is missing where `t` stands.
  [[noreturn]] void FailMissingOperand(const Token& t) const {
    const std::string expected = "a number, s, a parameter name, exp(...) or '('";
    if (t.kind == TokenKind::kEnd) {
      if (!has_last_) Fail(t.position, "", "expected " + expected);
      Fail(last_.position, last_.text,
           "the expression ends after '" + std::string(last_.text) + "': expected " + expected +
               " after it");
    }
    if (t.kind == TokenKind::kClose && has_last_ && last_.kind == TokenKind::kOpen) {
      Fail(last_.position, "()", "empty parentheses: expected an expression inside");
    }
    std::string hint;
    if (t.kind == TokenKind::kStar && has_last_ && last_.kind == TokenKind::kStar) {
      hint = " ('**' is not a power: write ^)";
    }
    Fail(t.position, t.text,
         "expected " + expected + ", found '" + std::string(t.text) + "'" + hint);
  }

  // Checks the result of an operation written at `op`.
  void CheckResult(const Value& v, const Token& op) const {
    if (!AllFinite(v.num) || !AllFinite(v.den)) {
      Fail(op.position, op.text,
           "a coefficient overflows double precision here (the expression's numbers are too "
           "large or the powers too high)");
    }
    if (v.den.IsZero()) {
      Fail(op.position, op.text,
           "a denominator underflows to zero in double precision here (its numbers are too "
           "small)");
    }
    if (v.num.Degree() > kMaxDegree || v.den.Degree() > kMaxDegree) {
      Fail(op.position, op.text,
           "the result would have degree " +
               std::to_string(std::max(v.num.Degree(), v.den.Degree())) +
               ", above the limit of expressions, " + std::to_string(kMaxDegree));
    }
    if (!std::isfinite(v.delay_s)) {
      Fail(op.position, op.text, "the delay overflows double precision here");
    }
    if (v.delay_s > 0.0 && !limits::DelayInLimits(v.delay_s)) {
      Fail(op.position, op.text,
           "the delay here, " + Shortest(v.delay_s) +
               " s, is refused: " + limits::DelayLimitMessage());
    }
  }

  // sum := term (('+' | '-') term)*
  Value ParseSum() {
    Value left = ParseTerm();
    while (lexer_.Peek().kind == TokenKind::kPlus || lexer_.Peek().kind == TokenKind::kMinus) {
      const Token op = Consume();
      Value right = ParseTerm();
      if (op.kind == TokenKind::kMinus) right.num = -right.num;
      left = Add(std::move(left), std::move(right), op);
    }
    return left;
  }

  Value Add(Value a, Value b, const Token& op) const {
    Value r;
    r.begin = a.begin;
    r.end = b.end;
    if (a.num.IsZero()) {
      r.delay_s = b.delay_s;
    } else if (b.num.IsZero() || SameDelay(a.delay_s, b.delay_s)) {
      r.delay_s = a.delay_s;
    } else {
      Fail(op.position, op.text,
           "the terms of this sum have different delays (" + Seconds(a.delay_s) + " on the left, " +
               Seconds(b.delay_s) +
               " on the right): a sum of different delays is not an input delay, so it is not "
               "N/D exp(-T s); give every term the same exp(-T*s) factor, or substitute a Pade "
               "approximant for the delays");
    }
    if (a.den == b.den) {
      r.num = a.num + b.num;
      r.den = std::move(a.den);
    } else {
      r.num = a.num * b.den + b.num * a.den;
      r.den = a.den * b.den;
    }
    CheckResult(r, op);
    return r;
  }

  // term := unary (('*' | '/') unary)*
  Value ParseTerm() {
    Value left = ParseUnary();
    while (lexer_.Peek().kind == TokenKind::kStar || lexer_.Peek().kind == TokenKind::kSlash) {
      const Token op = Consume();
      Value right = ParseUnary();
      Value r;
      r.begin = left.begin;
      r.end = right.end;
      if (op.kind == TokenKind::kStar) {
        r.num = left.num * right.num;
        r.den = left.den * right.den;
        r.delay_s = left.delay_s + right.delay_s;
        if (r.num.IsZero() && !left.num.IsZero() && !right.num.IsZero()) {
          Fail(op.position, op.text,
               "this product underflows to zero in double precision (its numbers are too "
               "small)");
        }
      } else {
        if (right.num.IsZero()) {
          Fail(right, "division by zero: the divisor '" + std::string(Text(right)) +
                          "' is identically zero");
        }
        if (right.delay_s != 0.0) {
          Fail(right, "division by a delay factor exp(-" + Shortest(right.delay_s) +
                          "*s) is a time advance exp(+T s), not an input delay: only delays "
                          "exp(-T*s) with T >= 0 can be represented");
        }
        r.num = left.num * right.den;
        r.den = left.den * right.num;
        r.delay_s = left.delay_s;
      }
      CheckResult(r, op);
      left = std::move(r);
    }
    return left;
  }

  // unary := ('+' | '-') unary | power
  Value ParseUnary() {
    const TokenKind k = lexer_.Peek().kind;
    if (k == TokenKind::kPlus || k == TokenKind::kMinus) {
      const Token op = Consume();
      const Nest nest(*this, op);
      Value v = ParseUnary();
      if (k == TokenKind::kMinus) v.num = -v.num;
      v.begin = op.position;
      return v;
    }
    return ParsePower();
  }

  // power := atom ('^' integer)?   with an optionally signed integer
  Value ParsePower() {
    Value base = ParseAtom();
    if (lexer_.Peek().kind != TokenKind::kCaret) return base;
    const Token caret = Consume();
    bool negative = false;
    std::size_t exponent_begin = lexer_.Peek().position;
    if (lexer_.Peek().kind == TokenKind::kPlus || lexer_.Peek().kind == TokenKind::kMinus) {
      negative = Consume().kind == TokenKind::kMinus;
    }
    const Token& t = lexer_.Peek();
    if (t.kind == TokenKind::kEnd) {
      Fail(caret.position, caret.text,
           "the expression ends after '^': expected an integer exponent (s^2, s^-1)");
    }
    const bool digits_only = t.kind == TokenKind::kNumber &&
                             t.text.find_first_not_of("0123456789") == std::string_view::npos;
    if (!digits_only) {
      const std::size_t end = t.position + t.text.size();
      const std::string_view written =
          lexer_.input().substr(exponent_begin, std::max(end, exponent_begin) - exponent_begin);
      Fail(exponent_begin, written,
           "the exponent after '^' must be an integer literal (s^2, s^-1, (s+1)^-2), not '" +
               std::string(written) + "'");
    }
    const Token number = Consume();
    long long k = 0;
    const auto [ptr, ec] =
        std::from_chars(number.text.data(), number.text.data() + number.text.size(), k);
    const std::string_view written = lexer_.input().substr(
        exponent_begin, number.position + number.text.size() - exponent_begin);
    if (ec != std::errc() || k > kMaxExponent) {
      Fail(exponent_begin, written,
           "the exponent " + std::string(written) +
               " is beyond the limit of expressions, |k| <= " + std::to_string(kMaxExponent));
    }
    if (negative) k = -k;
    Value r;
    r.begin = base.begin;
    r.end = number.position + number.text.size();
    const long long magnitude = k < 0 ? -k : k;
    const long long degree = std::max(base.num.Degree(), base.den.Degree()) * magnitude;
    if (degree > kMaxDegree) {
      Fail(r, "the power would have degree " + std::to_string(degree) +
                  ", above the limit of expressions, " + std::to_string(kMaxDegree));
    }
    const int m = static_cast<int>(magnitude);
    if (k == 0) {
      if (base.num.IsZero()) Fail(r, "0^0 is undefined");
      r.num = Polynomial::Constant(1.0);
      r.den = Polynomial::Constant(1.0);
    } else if (k > 0) {
      r.num = base.num.Pow(m);
      r.den = base.den.Pow(m);
      r.delay_s = base.delay_s * static_cast<double>(m);
    } else {
      if (base.num.IsZero()) {
        Fail(r, "division by zero: a negative power of '" + std::string(Text(base)) +
                    "', which is identically zero");
      }
      if (base.delay_s != 0.0) {
        Fail(r,
             "a negative power of a delay factor is a time advance exp(+T s), not an input "
             "delay: only delays exp(-T*s) with T >= 0 can be represented");
      }
      r.num = base.den.Pow(m);
      r.den = base.num.Pow(m);
    }
    CheckResult(r, caret);
    return r;
  }

  // atom := number | 's' | name | '(' sum ')' | 'exp' '(' sum ')'
  Value ParseAtom() {
    const Token& peek = lexer_.Peek();
    if (peek.kind == TokenKind::kNumber) {
      const Token t = Consume();
      return Constant(t.value, t);
    }
    if (peek.kind == TokenKind::kOpen) {
      const Token open = Consume();
      const Nest nest(*this, open);
      if (lexer_.Peek().kind == TokenKind::kClose) FailMissingOperand(lexer_.Peek());
      Value v = ParseSum();
      ExpectAfterOperand(TokenKind::kClose, &open);
      const Token close = Consume();
      v.begin = open.position;
      v.end = close.position + 1;
      return v;
    }
    if (peek.kind != TokenKind::kName) FailMissingOperand(peek);
    const Token name = Consume();
    if (name.text == "s") {
      Value v;
      v.num = Polynomial::S();
      v.begin = name.position;
      v.end = name.position + 1;
      return v;
    }
    if (name.text == "exp") return ParseExp(name);
    const auto it = parameters_.find(name.text);
    if (it == parameters_.end()) FailUnknownName(name);
    if (!std::isfinite(it->second)) {
      Fail(name.position, name.text,
           "the parameter '" + std::string(name.text) + "' has the value " + Shortest(it->second) +
               ", which is not a finite number");
    }
    return Constant(it->second, name);
  }

  static Value Constant(double c, const Token& t) {
    Value v;
    v.num = Polynomial::Constant(c);
    v.begin = t.position;
    v.end = t.position + t.text.size();
    return v;
  }

  [[noreturn]] void FailUnknownName(const Token& name) const {
    std::string lower(name.text);
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "nan" || lower == "inf" || lower == "infinity") {
      Fail(name.position, name.text,
           "'" + std::string(name.text) +
               "' is not accepted: every number of an expression must be finite");
    }
    std::string known;
    if (parameters_.empty()) {
      known = "no parameters are defined";
    } else {
      known = "the known parameters are";
      const char* sep = " ";
      for (const auto& [key, value] : parameters_) {
        known += sep + key;
        sep = ", ";
      }
    }
    std::string hint;
    if (lower == "s" || lower == "exp") hint = " (names are case-sensitive: write " + lower + ")";
    Fail(name.position, name.text,
         "unknown name '" + std::string(name.text) + "'" + hint + "; " + known +
             " (s is the Laplace variable and exp(-T*s) a delay)");
  }

  // 'exp' '(' sum ')': the argument must be -T*s with T >= 0 a constant.
  Value ParseExp(const Token& name) {
    if (lexer_.Peek().kind != TokenKind::kOpen) {
      const Token& t = lexer_.Peek();
      if (t.kind == TokenKind::kEnd) {
        Fail(name.position, name.text, "expected '(' after exp: write exp(-T*s)");
      }
      Fail(t.position, t.text, "expected '(' after exp: write exp(-T*s)");
    }
    const Token open = Consume();
    const Nest nest(*this, name);
    if (lexer_.Peek().kind == TokenKind::kClose) FailMissingOperand(lexer_.Peek());
    const Value arg = ParseSum();
    ExpectAfterOperand(TokenKind::kClose, &open);
    const Token close = Consume();
    const std::string form = "exp(...) must be a delay exp(-T*s) with a constant T >= 0";
    if (arg.delay_s != 0.0) Fail(arg, form + ": its argument cannot contain a delay itself");
    if (arg.den.Degree() != 0) {
      Fail(arg, form + ": its argument is a ratio of polynomials in s, not linear in s");
    }
    if (arg.num.Degree() > 1) {
      Fail(arg,
           form + ": its argument has degree " + std::to_string(arg.num.Degree()) + " in s, not 1");
    }
    if (arg.num[0] != 0.0) {
      Fail(arg, form + ": its argument has a constant term, " + Shortest(arg.num[0] / arg.den[0]) +
                    " (a constant factor is written as a number)");
    }
    const double delay_s = -(arg.num[1] / arg.den[0]);
    if (!std::isfinite(delay_s)) Fail(arg, form + ": T overflows double precision");
    if (delay_s > 0.0 && !limits::DelayInLimits(delay_s)) {
      Fail(arg, "the delay " + Shortest(delay_s) + " s is refused: " + limits::DelayLimitMessage());
    }
    if (delay_s < 0.0) {
      Fail(arg, form + ": this argument is +" + Shortest(-delay_s) +
                    "*s, a time advance (non-causal), not a delay");
    }
    Value v;
    v.num = Polynomial::Constant(1.0);
    v.delay_s = delay_s + 0.0;  // -0 becomes +0
    v.begin = name.position;
    v.end = close.position + 1;
    return v;
  }

  ExpressionLexer lexer_;
  const Parameters& parameters_;
  const std::string& input_name_;
  Token last_;
  bool has_last_ = false;
  int depth_ = 0;  ///< levels of nesting open now (Nest)
};

}  // namespace

TransferFunction ParseTransferFunction(std::string_view text, const Parameters& parameters,
                                       const std::string& input_name) {
  return Parser(text, parameters, input_name).Parse();
}

}  // namespace locus
