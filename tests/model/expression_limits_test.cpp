// The expression parser's input limits (issue 24): nesting deeper than 200 levels of
// parentheses, exp(...) and signs is refused with the position of the first level too deep
// (no stack overflow however deep the input); delays outside [1e-290, 1e100] s are refused at
// the argument of the exp(...) that gives them.
#include <gtest/gtest.h>

#include <string>

#include "locus/core/error.hpp"
#include "locus/model/expression.hpp"

namespace locus {
namespace {

std::string Repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// The InputError of parsing `text`, which must fail.
InputError ErrorOf(const std::string& text) {
  try {
    (void)ParseTransferFunction(text, {}, "MODEL");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for an input of " << text.size() << " characters";
  return InputError("none");
}

TEST(ExpressionLimits, ParenthesesAtTheLimitParse) {
  const TransferFunction g =
      ParseTransferFunction("1/" + Repeat("(", 199) + "s+2" + Repeat(")", 199));
  ASSERT_EQ(g.Den().Degree(), 1);
  EXPECT_EQ(g.Den()[0], 2.0);
  EXPECT_EQ(g.Den()[1], 1.0);
}

TEST(ExpressionLimits, ParenthesesBeyondTheLimitNameTheLevel) {
  for (int depth : {201, 5000, 200000}) {
    const InputError e = ErrorOf(Repeat("(", depth) + "s" + Repeat(")", depth));
    ASSERT_TRUE(e.where().position.has_value());
    EXPECT_EQ(*e.where().position, 200u) << depth;  // the 201st '('
    EXPECT_NE(e.message().find("nesting deeper than 200 levels at column 201"), std::string::npos)
        << e.message();
  }
}

TEST(ExpressionLimits, SignsAndExpCountAsLevels) {
  // 200 signs are 200 levels; the 201st fails.
  EXPECT_NO_THROW((void)ParseTransferFunction(Repeat("-", 200) + "s"));
  EXPECT_EQ(*ErrorOf(Repeat("-", 100000) + "s").where().position, 200u);
  // exp(-exp(-...: each exp and each '-' is a level, so the 201st level is the 101st exp,
  // at 5 * 100 = 500.
  const InputError e = ErrorOf(Repeat("exp(-", 3000) + "s" + Repeat(")", 3000));
  EXPECT_EQ(*e.where().position, 500u);
  EXPECT_EQ(e.where().text, "exp");
}

TEST(ExpressionLimits, DelaysOutsideTheLimitsAreRefusedAtTheirExp) {
  for (const char* text : {"exp(-1e-320*s)/(s+1)", "exp(-3e-308*s)/(s+1)", "exp(-1e-300*s)/(s+1)",
                           "exp(-1e101*s)/(s+1)"}) {
    const InputError e = ErrorOf(text);
    EXPECT_EQ(*e.where().position, 4u) << text;  // the argument of exp, after "exp(
    EXPECT_NE(e.message().find("from 1e-290 s to 1e100 s"), std::string::npos) << e.message();
  }
  EXPECT_DOUBLE_EQ(ParseTransferFunction("exp(-1e-290*s)/(s+1)").Delay(), 1e-290);
  EXPECT_DOUBLE_EQ(ParseTransferFunction("exp(-1e6*s)/(s+1)").Delay(), 1e6);
  EXPECT_DOUBLE_EQ(ParseTransferFunction("exp(-0*s)/(s+1)").Delay(), 0.0);
}

}  // namespace
}  // namespace locus
