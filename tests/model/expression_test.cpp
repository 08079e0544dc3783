// Tests of ParseTransferFunction. Expected polynomials are expanded by hand (exact decimal
// arithmetic, checked with python3 fractions) or come from closed forms (binomial coefficients,
// the roots of s^2 + 2 zeta w s + w^2); every error case pins the position and the text.
#include "locus/model/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "locus/core/error.hpp"
#include "locus/delay/tolerances.hpp"

namespace locus {
namespace {

// Compares p with `descending` coefficient by coefficient, to `rel` of each expected value.
void ExpectPoly(const Polynomial& p, const std::vector<double>& descending, double rel = 4e-16) {
  ASSERT_EQ(p.Degree(), static_cast<int>(descending.size()) - 1) << p.ToString();
  for (std::size_t i = 0; i < descending.size(); ++i) {
    const int power = static_cast<int>(descending.size() - 1 - i);
    EXPECT_NEAR(p[power], descending[i], rel * std::abs(descending[i]))
        << "coefficient of s^" << power << " in " << p.ToString();
  }
}

void ExpectTf(const TransferFunction& g, const std::vector<double>& num,
              const std::vector<double>& den, double delay_s = 0.0) {
  ExpectPoly(g.Num(), num);
  ExpectPoly(g.Den(), den);
  EXPECT_EQ(g.Delay(), delay_s);
}

// The input must be refused with an InputError at `position` naming `text`, whose message
// contains `message_part`.
void ExpectError(const std::string& input, std::size_t position, const std::string& text,
                 const std::string& message_part, const Parameters& parameters = {}) {
  SCOPED_TRACE("input: \"" + input + "\"");
  try {
    const TransferFunction g = ParseTransferFunction(input, parameters, "MODEL");
    ADD_FAILURE() << "accepted as " << g.ToString();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "MODEL");
    ASSERT_TRUE(e.where().position.has_value()) << e.what();
    EXPECT_EQ(*e.where().position, position) << e.what();
    EXPECT_EQ(e.where().text, text) << e.what();
    EXPECT_NE(e.message().find(message_part), std::string::npos)
        << "message: " << e.message() << "\nexpected to contain: " << message_part;
    EXPECT_NE(std::string(e.what()).find("position " + std::to_string(position)), std::string::npos)
        << e.what();
  }
}

// ---- The issue's examples ---------------------------------------------------------------------

TEST(Expression, IssueExampleVehicleWithPilotLead) {
  const auto g = ParseTransferFunction("0.167*(s+0.475)*(s^2+2*0.99*0.163*s+0.163^2)/(s*(s+0.25))");
  // 0.167 (s + 0.475)(s^2 + 0.32274 s + 0.026569), expanded exactly:
  //   s^3 + 0.79774 s^2 + 0.1798705 s + 0.012620275, times 0.167.
  ExpectTf(g, {0.167, 0.13322258, 0.0300383735, 0.002107585925}, {1.0, 0.25, 0.0});
  EXPECT_NEAR(g.ZpkGain(), 0.167, 1e-16);

  // Zeros: -0.475 and -zeta w +- j w sqrt(1 - zeta^2), zeta = 0.99, w = 0.163 (closed form).
  const Zpk zpk = g.ToZpk();
  ASSERT_EQ(zpk.zeros.size(), 3u);
  const double re = -0.99 * 0.163;
  const double im = 0.163 * std::sqrt(1.0 - 0.99 * 0.99);
  int found = 0;
  for (const Complex& z : zpk.zeros) {
    if (std::abs(z - Complex(-0.475, 0.0)) < 1e-13) ++found;
    if (std::abs(z - Complex(re, im)) < 1e-13) ++found;
    if (std::abs(z - Complex(re, -im)) < 1e-13) ++found;
  }
  EXPECT_EQ(found, 3);
  ASSERT_EQ(zpk.poles.size(), 2u);
  EXPECT_TRUE((zpk.poles[0] == Complex(0.0) && std::abs(zpk.poles[1] + 0.25) < 1e-15) ||
              (zpk.poles[1] == Complex(0.0) && std::abs(zpk.poles[0] + 0.25) < 1e-15));
}

TEST(Expression, IssueExampleDelayedIntegrator) {
  ExpectTf(ParseTransferFunction("0.77*exp(-0.5*s)/s"), {0.77}, {1.0, 0.0}, 0.5);
}

TEST(Expression, DesignExample) {
  // 0.77 * 100 = 77 and 77 * 5 = 385 are exact in double.
  ExpectTf(ParseTransferFunction("0.77*exp(-0.5*s)*100*(s+5)/(s*(s^2+14.14*s+100))"), {77.0, 385.0},
           {1.0, 14.14, 100.0, 0.0}, 0.5);
}

TEST(Expression, NamedParameters) {
  const Parameters p{{"K", 2.5}, {"tau", 0.3}};
  ExpectTf(ParseTransferFunction("K*exp(-tau*s)/(s*(s+1))", p), {2.5}, {1.0, 1.0, 0.0}, 0.3);
  ExpectTf(ParseTransferFunction("K/(tau*s+1)", p), {2.5}, {0.3, 1.0});
  // Names with digits and underscores, and a parameter that is zero.
  const Parameters q{{"K_2", 4.0}, {"T2", 0.0}};
  ExpectTf(ParseTransferFunction("K_2*(s+T2)", q), {4.0, 0.0}, {1.0});
}

TEST(Expression, DelayForms) {
  const Parameters p{{"T", 0.25}};
  EXPECT_EQ(ParseTransferFunction("exp(-T*s)", p).Delay(), 0.25);
  EXPECT_EQ(ParseTransferFunction("exp(-s*T)", p).Delay(), 0.25);
  EXPECT_EQ(ParseTransferFunction("exp(-(0.2+0.3)*s)").Delay(), 0.5);
  EXPECT_EQ(ParseTransferFunction("exp(-0.5*s)").Delay(), 0.5);
  EXPECT_EQ(ParseTransferFunction("exp(-s/4)").Delay(), 0.25);
  EXPECT_EQ(ParseTransferFunction("exp(-(s))").Delay(), 1.0);
  EXPECT_EQ(ParseTransferFunction("exp(- s * 2)").Delay(), 2.0);
  // exp(0) and exp(-0*s) are delays of zero (and not -0).
  for (const char* zero : {"exp(-0*s)", "exp(0*s)", "exp(0)"}) {
    const auto g = ParseTransferFunction(zero);
    EXPECT_EQ(g.Delay(), 0.0) << zero;
    EXPECT_FALSE(std::signbit(g.Delay())) << zero;
    ExpectTf(g, {1.0}, {1.0});
  }
}

TEST(Expression, ProductsAddDelaysAndPowersMultiplyThem) {
  EXPECT_EQ(ParseTransferFunction("exp(-s)*exp(-2*s)").Delay(), 3.0);
  EXPECT_EQ(ParseTransferFunction("exp(-0.5*s)^3").Delay(), 1.5);
  EXPECT_EQ(ParseTransferFunction("exp(-s)^0").Delay(), 0.0);
  ExpectTf(ParseTransferFunction("2*exp(-0.5*s)/(s+1)*exp(-0.25*s)"), {2.0}, {1.0, 1.0}, 0.75);
}

TEST(Expression, SumsOfEqualDelays) {
  ExpectTf(ParseTransferFunction("(s+1)*exp(-0.1*s) + 2*exp(-0.1*s)"), {1.0, 3.0}, {1.0}, 0.1);
  // 0.1 + 0.2 differs from 0.3 by one rounding: the same delay (tol::kDelayMatch); the left
  // one is kept.
  const auto g = ParseTransferFunction("exp(-0.1*s)*exp(-0.2*s) + exp(-0.3*s)");
  EXPECT_EQ(g.Delay(), 0.1 + 0.2);
  ExpectTf(g, {2.0}, {1.0}, 0.1 + 0.2);
  // An identically zero term has no delay of its own.
  ExpectTf(ParseTransferFunction("0*exp(-s) + 1/s"), {1.0}, {1.0, 0.0});
  ExpectTf(ParseTransferFunction("exp(-2*s)/s - 0"), {1.0}, {1.0, 0.0}, 2.0);
}

// ---- Arithmetic and precedence ----------------------------------------------------------------

TEST(Expression, UnaryMinusBindsLooserThanPower) {
  ExpectTf(ParseTransferFunction("-s^2"), {-1.0, 0.0, 0.0}, {1.0});
  ExpectTf(ParseTransferFunction("-2^2"), {-4.0}, {1.0});
  ExpectTf(ParseTransferFunction("(-2)^2"), {4.0}, {1.0});
  ExpectTf(ParseTransferFunction("--s"), {1.0, 0.0}, {1.0});
  ExpectTf(ParseTransferFunction("+s"), {1.0, 0.0}, {1.0});
  ExpectTf(ParseTransferFunction("2*-s"), {-2.0, 0.0}, {1.0});
}

TEST(Expression, DivisionAndSubtractionAreLeftAssociative) {
  ExpectTf(ParseTransferFunction("2/s/s"), {2.0}, {1.0, 0.0, 0.0});
  ExpectTf(ParseTransferFunction("1/2*s"), {1.0, 0.0}, {2.0});  // (1/2)*s
  ExpectTf(ParseTransferFunction("s-1-1"), {1.0, -2.0}, {1.0});
  ExpectTf(ParseTransferFunction("1+2*3^2"), {19.0}, {1.0});
}

TEST(Expression, IntegerPowersIncludingNegative) {
  ExpectTf(ParseTransferFunction("(s+1)^-2"), {1.0}, {1.0, 2.0, 1.0});
  ExpectTf(ParseTransferFunction("s^-1"), {1.0}, {1.0, 0.0});
  ExpectTf(ParseTransferFunction("s^+2"), {1.0, 0.0, 0.0}, {1.0});
  ExpectTf(ParseTransferFunction("(s/(s+2))^-1"), {1.0, 2.0}, {1.0, 0.0});
  ExpectTf(ParseTransferFunction("2^-1"), {1.0}, {2.0});
  ExpectTf(ParseTransferFunction("(s+3)^0"), {1.0}, {1.0});
  // (s + 1)^40: binomial coefficients, all exact in double.
  const auto g = ParseTransferFunction("(s+1)^40");
  ASSERT_EQ(g.Num().Degree(), 40);
  EXPECT_EQ(g.Num()[0], 1.0);
  EXPECT_EQ(g.Num()[1], 40.0);
  EXPECT_EQ(g.Num()[20], 137846528820.0);  // C(40, 20)
  EXPECT_EQ(g.Num()[40], 1.0);
  // The degree limit itself is accepted.
  EXPECT_EQ(ParseTransferFunction("s^1000").Num().Degree(), 1000);
  EXPECT_EQ(ParseTransferFunction("s^-1000").Den().Degree(), 1000);
}

TEST(Expression, SumsUseThePlainCommonDenominatorWithoutCancelling) {
  // 1/s + 1/(s+1) = (s + 1 + s) / (s (s + 1)).
  ExpectTf(ParseTransferFunction("1/s + 1/(s+1)"), {2.0, 1.0}, {1.0, 1.0, 0.0});
  // Equal denominators are added over the one denominator.
  ExpectTf(ParseTransferFunction("1/(s+1) + 2/(s+1)"), {3.0}, {1.0, 1.0});
  // No silent cancellation of common factors.
  ExpectTf(ParseTransferFunction("s/s"), {1.0, 0.0}, {1.0, 0.0});
  ExpectTf(ParseTransferFunction("(s+1)/(s+1)"), {1.0, 1.0}, {1.0, 1.0});
  ExpectTf(ParseTransferFunction("(s^2-1)/(s-1)"), {1.0, 0.0, -1.0}, {1.0, -1.0});
  // Differences that vanish exactly are the zero polynomial.
  EXPECT_TRUE(ParseTransferFunction("s - s").Num().IsZero());
}

// ---- Numbers ----------------------------------------------------------------------------------

TEST(Expression, EveryCppFloatingLiteralForm) {
  const std::vector<std::pair<const char*, double>> cases = {
      {"1", 1.0},
      {"1.", 1.0},
      {".5", 0.5},
      {"0.5", 0.5},
      {"1e-3", 1e-3},
      {"2.5E+2", 2.5e2},
      {"1.e1", 10.0},
      {"007", 7.0},
      {"0x1.8p1", 3.0},
      {"0X1P-2", 0.25},
      {"0x.8p0", 0.5},
      {"0x10", 16.0},
      {"0xAp0", 10.0},
      {"1E0", 1.0},
      {"4e-320", 4e-320},
      {"0.1", 0.1},
      {"1.7976931348623157e308", std::numeric_limits<double>::max()},
  };
  for (const auto& [text, value] : cases) {
    const auto g = ParseTransferFunction(text);
    ASSERT_EQ(g.Num().Degree(), 0) << text;
    EXPECT_EQ(g.Num()[0], value) << text;
  }
}

TEST(Expression, WhitespaceIsIgnored) {
  ExpectTf(ParseTransferFunction(" \t1 / ( s +\n1 ) "), {1.0}, {1.0, 1.0});
}

TEST(Expression, InputNameAppearsInErrors) {
  try {
    ParseTransferFunction("s+", {}, "loop.toml key 'plant'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "loop.toml key 'plant'");
    EXPECT_EQ(std::string(e.what()).rfind("loop.toml key 'plant', position 1 ('+'): ", 0), 0u)
        << e.what();
  }
}

// ---- Errors -----------------------------------------------------------------------------------

TEST(ExpressionErrors, Empty) {
  ExpectError("", 0, "", "empty expression");
  ExpectError("   ", 0, "", "empty expression");
}

TEST(ExpressionErrors, UnbalancedParentheses) {
  ExpectError("(s+1", 0, "(", "never closed");
  ExpectError("((s)", 0, "(", "never closed");
  ExpectError("1/(s*(s+1)", 2, "(", "never closed");
  ExpectError("s+1)", 3, ")", "no matching '('");
  ExpectError(")", 0, ")", "expected a number");
  ExpectError("()", 0, "()", "empty parentheses");
  ExpectError("exp(-0.5*s", 3, "(", "never closed");
}

TEST(ExpressionErrors, TrailingOrMisplacedOperator) {
  ExpectError("s+", 1, "+", "ends after '+'");
  ExpectError("2*s/", 3, "/", "ends after '/'");
  ExpectError("-", 0, "-", "ends after '-'");
  ExpectError("s^", 1, "^", "integer exponent");
  ExpectError("*s", 0, "*", "expected a number, s");
  ExpectError("s+*2", 2, "*", "found '*'");
  ExpectError("s**2", 2, "*", "'**' is not a power");
  ExpectError("s^2^3", 3, "^", "(a^2)^3");
}

TEST(ExpressionErrors, ImplicitMultiplication) {
  ExpectError("(s+1)(s+2)", 5, "(", "implicit multiplication");
  ExpectError("2 s", 2, "s", "implicit multiplication");
  ExpectError("2s", 0, "2s", "write 2*s");
  ExpectError("s 2", 2, "2", "implicit multiplication");
}

TEST(ExpressionErrors, UnknownNames) {
  ExpectError("K*s", 0, "K", "no parameters are defined");
  const Parameters p{{"tau", 0.1}, {"K2", 3.0}};
  ExpectError("K*exp(-tau*s)", 0, "K", "the known parameters are K2, tau", p);
  ExpectError("1/(S+1)", 3, "S", "case-sensitive: write s");
  ExpectError("x", 0, "x", "unknown name 'x'");
}

TEST(ExpressionErrors, ReservedParameterNames) {
  for (const char* name : {"s", "exp"}) {
    try {
      ParseTransferFunction("1", Parameters{{name, 1.0}}, "MODEL");
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().key, name);
      EXPECT_NE(e.message().find("reserved"), std::string::npos) << e.what();
    }
  }
}

TEST(ExpressionErrors, NonFiniteParameter) {
  const Parameters p{{"K", std::numeric_limits<double>::quiet_NaN()}};
  ExpectError("2*K", 2, "K", "not a finite number", p);
}

TEST(ExpressionErrors, BadNumbers) {
  ExpectError("1e", 0, "1e", "has no digits");
  ExpectError("s+1e", 2, "1e", "has no digits");
  ExpectError("1e+", 0, "1e+", "has no digits");
  ExpectError("1..2", 0, "1..2", "at most one decimal point");
  ExpectError("1.2.3", 0, "1.2.3", "at most one decimal point");
  ExpectError("1e2.5", 0, "1e2.5", "exponent of a number must be an integer");
  ExpectError(".", 0, ".", "at least one digit");
  ExpectError("1f", 0, "1f", "suffixes");
  ExpectError("0x1.8", 0, "0x1.8", "binary exponent p");
  ExpectError("0x", 0, "0x", "hex digits");
  ExpectError("0x1p", 0, "0x1p", "has no digits");
}

TEST(ExpressionErrors, NonFiniteAndOutOfRangeNumbers) {
  ExpectError("nan", 0, "nan", "must be finite");
  ExpectError("inf", 0, "inf", "must be finite");
  ExpectError("2*Infinity", 2, "Infinity", "must be finite");
  ExpectError("NaN*s", 0, "NaN", "must be finite");
  ExpectError("1e999", 0, "1e999", "overflows");
  ExpectError("s+1e-400", 2, "1e-400", "underflows");
  ExpectError("1e200*1e200", 5, "*", "overflows");
  ExpectError("1/(1e-200*1e-200)", 9, "*", "underflows");
}

TEST(ExpressionErrors, DelayForms) {
  ExpectError("exp(s)", 4, "s", "time advance");
  ExpectError("exp(+0.5*s)", 4, "+0.5*s", "time advance");
  ExpectError("exp(-s*s)", 4, "-s*s", "degree 2");
  ExpectError("exp(-s-1)", 4, "-s-1", "constant term");
  ExpectError("exp(-1)", 4, "-1", "constant term");
  ExpectError("exp(-1/s)", 4, "-1/s", "not linear in s");
  ExpectError("exp(exp(-s))", 4, "exp(-s)", "cannot contain a delay");
  ExpectError("exp()", 3, "()", "empty parentheses");
  ExpectError("exp*2", 3, "*", "expected '(' after exp");
  ExpectError("2*exp", 2, "exp", "expected '(' after exp");
  ExpectError("1/exp(-s)", 2, "exp(-s)", "time advance");
  ExpectError("1/(s*exp(-0.5*s))", 2, "(s*exp(-0.5*s))", "time advance");
  ExpectError("exp(-s)^-1", 0, "exp(-s)^-1", "time advance");
}

TEST(ExpressionErrors, SumsOfDifferentDelays) {
  ExpectError("exp(-s)+1", 7, "+", "a sum of different delays is not an input delay");
  ExpectError("1 - exp(-0.5*s)/s", 2, "-", "different delays");
  ExpectError("exp(-s)/s + exp(-2*s)", 10, "+", "different delays");
}

TEST(ExpressionErrors, Exponents) {
  ExpectError("s^1.5", 2, "1.5", "integer");
  ExpectError("s^-1.5", 2, "-1.5", "integer");
  ExpectError("s^x", 2, "x", "integer");
  ExpectError("s^(2)", 2, "(", "integer");
  ExpectError("s^100000", 2, "100000", "|k| <= 1000");
  ExpectError("s^-1001", 2, "-1001", "|k| <= 1000");
  ExpectError("s^99999999999999999999", 2, "99999999999999999999", "|k| <= 1000");
  ExpectError("(s^2+1)^501", 0, "(s^2+1)^501", "degree 1002");
  ExpectError("s^600*s^600", 5, "*", "degree 1200");
  ExpectError("0^0", 0, "0^0", "undefined");
  ExpectError("0^-1", 0, "0^-1", "division by zero");
}

TEST(ExpressionErrors, DivisionByZero) {
  ExpectError("1/0", 2, "0", "division by zero");
  ExpectError("0/0", 2, "0", "division by zero");
  ExpectError("1/(s-s)", 2, "(s-s)", "identically zero");
  ExpectError("s/(0*s)", 2, "(0*s)", "identically zero");
}

TEST(ExpressionErrors, UnexpectedCharacters) {
  ExpectError("s@1", 1, "@", "unexpected character");
  ExpectError("s+1,5", 3, ",", "decimal point is '.'");
  ExpectError(
      "s\xe2\x88\x92"
      "1",
      1, "\xe2\x88\x92", "write '-'");  // U+2212 minus sign
  ExpectError("[s+1]", 0, "[", "parentheses");
}

}  // namespace
}  // namespace locus
