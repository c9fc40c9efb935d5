#include <gtest/gtest.h>

#include <cmath>

#include "attack/expression.h"
#include "util/error.h"

namespace accattack {
namespace {

std::string ErrorOf(const std::string& text, const std::string& var,
                    const std::map<std::string, double>& constants = {}) {
  try {
    Expression::Compile(text, var, constants);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(Expression, EvaluatesPaperAttacks) {
  const Expression g = Expression::Compile("0.4*sin(s) - 0.5*s", "s");
  EXPECT_DOUBLE_EQ(g(2.0), 0.4 * std::sin(2.0) - 1.0);
  const Expression h = Expression::Compile("-0.9*dv", "dv");
  EXPECT_DOUBLE_EQ(h(-3.0), 2.7);
}

TEST(Expression, NamedConstantsAreUsable) {
  const Expression g = Expression::Compile("r1*s", "s", {{"r1", -0.25}});
  EXPECT_DOUBLE_EQ(g(8.0), -2.0);
}

TEST(Expression, MovedExpressionKeepsItsVariable) {
  Expression a = Expression::Compile("2*s", "s");
  Expression b = std::move(a);
  EXPECT_DOUBLE_EQ(b(3.0), 6.0);
}

TEST(Expression, NonFiniteValuesAreReturnedNotThrown) {
  const Expression g = Expression::Compile("1/s", "s");
  EXPECT_TRUE(std::isinf(g(0.0)));
}

TEST(Expression, UnknownVariableIsNamed) {
  const std::string e = ErrorOf("0.5*x + s", "s");
  EXPECT_NE(e.find("unknown variable 'x'"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: s"), std::string::npos) << e;
  // The other measurement's variable is not allowed either.
  EXPECT_NE(ErrorOf("dv", "s").find("unknown variable 'dv'"), std::string::npos);
}

TEST(Expression, SyntaxErrorsAreReported) {
  const std::string e = ErrorOf("0.5*(s", "s");
  EXPECT_NE(e.find("cannot parse expression '0.5*(s'"), std::string::npos) << e;
  EXPECT_FALSE(ErrorOf("s +* 2", "s").empty());
  EXPECT_NE(ErrorOf("   ", "s").find("empty"), std::string::npos);
  EXPECT_FALSE(ErrorOf("sinn(s)", "s").empty());
}

// Issue 19: muParser evaluates an assignment and a comma list; neither is a function of s.
TEST(Expression, AssignmentAndCommaListsAreRefused) {
  EXPECT_EQ(ErrorOf("s=5", "s"),
            "expression 's=5' assigns with '=' at position 1: an attack or speed function only "
            "computes a value (compare with ==)");
  EXPECT_NE(ErrorOf("(s=3)*2", "s").find("assigns with '=' at position 2"), std::string::npos);
  EXPECT_NE(ErrorOf("dv = -dv", "dv").find("assigns with '='"), std::string::npos);
  EXPECT_EQ(ErrorOf("1,2", "s"),
            "expression '1,2' is a list of 2 values separated by commas, expected one value (commas "
            "separate only the arguments of a function such as min(s, 5))");
  EXPECT_NE(ErrorOf("s, -s, 0", "s").find("is a list of 3 values"), std::string::npos);
  // Comparisons and function arguments are fine.
  for (const char* ok : {"s==5", "s<=5", "s>=5", "s!=5", "min(s, 2)", "sum(1,2,3)*s",
                         "s>0 ? -s : 0"}) {
    EXPECT_EQ(ErrorOf(ok, "s"), "") << ok;
  }
  EXPECT_DOUBLE_EQ(Expression::Compile("s>=5", "s")(5.0), 1.0);
}

}  // namespace
}  // namespace accattack
