// The optional keys of a [[plot]] table (title, delay, gains, window, xlim, ylim): parsed with
// their locations, and every bad value an InputError naming plot[N].key with line and column.
#include <gtest/gtest.h>

#include "locus/core/error.hpp"
#include "locus/scenario/scenario.hpp"

namespace locus {
namespace {

const std::string kHead = R"toml([model]
expression = "2*exp(-0.2*s)/(s*(s+1))"
[[plot]]
type = "bode"
file = "a.svg"
)toml";

// kHead followed by `more` (append: GCC 12 warns falsely on operator+ with a literal).
std::string WithHead(const std::string& more) {
  std::string text = kHead;
  text.append(more);
  return text;
}

InputError ErrorOf(const std::string& plot) {
  try {
    ParseScenario(WithHead(plot), "bad.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << plot;
  return InputError("none");
}

TEST(ScenarioPlotKeys, EveryKeyWithItsLocation) {
  const Scenario sc = ParseScenario(WithHead(R"toml([[plot]]
type = "rlocus"
file = "b.png"
title = "Exact"
delay = "exact"
gains = [0.01, 100.0]
window = { re = [-4.0, 1.0], im = [-5.0, 5.0] }
xlim = [-3.0, 1.0]
ylim = [-2, 2]
)toml"),
                                    "good.toml", "/tmp/x");
  ASSERT_EQ(sc.plots.size(), 2u);
  const ScenarioPlot& a = sc.plots[0];
  EXPECT_TRUE(a.title.empty());
  EXPECT_TRUE(a.delay.empty());  // [analysis] applies
  EXPECT_FALSE(a.gains || a.window || a.xlim || a.ylim);
  const ScenarioPlot& b = sc.plots[1];
  EXPECT_EQ(b.index, 1u);
  EXPECT_EQ(b.file, "/tmp/x/b.png");
  EXPECT_EQ(b.title, "Exact");
  EXPECT_EQ(b.delay, "exact");
  ASSERT_TRUE(b.gains && b.window && b.xlim && b.ylim);
  EXPECT_EQ(*b.gains, std::make_pair(0.01, 100.0));
  EXPECT_EQ(b.window->re_min, -4.0);
  EXPECT_EQ(b.window->re_max, 1.0);
  EXPECT_EQ(b.window->im_min, -5.0);
  EXPECT_EQ(b.window->im_max, 5.0);
  EXPECT_EQ(*b.xlim, std::make_pair(-3.0, 1.0));
  EXPECT_EQ(*b.ylim, std::make_pair(-2.0, 2.0));  // integers are numbers
  // Where each key is, for the messages only the command can give.
  const InputLocation w = b.Where("window");
  EXPECT_EQ(w.input, "good.toml");
  EXPECT_EQ(w.key, "plot[1].window");
  EXPECT_EQ(w.line, 12u);
  EXPECT_EQ(w.column, 10u);
  // A key not given: the file and the key, no line.
  const InputLocation t = a.Where("window");
  EXPECT_EQ(t.key, "plot[0].window");
  EXPECT_FALSE(t.line.has_value());
}

TEST(ScenarioPlotKeys, BadValuesNameTheKeyAndItsPlace) {
  struct Case {
    std::string plot;
    std::string key;
    std::size_t line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"colour = 1\n", "plot[0].colour", 6, "unknown key"},
      {"delay = \"pade:99\"\n", "plot[0].delay", 6, "pade:N"},
      {"delay = 3\n", "plot[0].delay", 6, "expected a string"},
      {"gains = [1.0, 10.0]\n", "plot[0].gains", 6, "only for type = \"rlocus\""},
      {"window = { re = [-1.0, 1.0], im = [-1.0, 1.0] }\n", "plot[0].window", 6, "only for type"},
      {"xlim = [1.0, 1.0]\n", "plot[0].xlim", 6, "low < high"},
      {"ylim = [0.0]\n", "plot[0].ylim", 6, "[low, high]"},
      {"xlim = [0.0, nan]\n", "plot[0].xlim[1]", 6, "finite"},
      {"title = [\"a\"]\n", "plot[0].title", 6, "expected a string"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf(c.plot);
    EXPECT_EQ(e.where().key, c.key) << c.plot << e.what();
    EXPECT_EQ(e.where().line, c.line) << c.plot << e.what();
    EXPECT_NE(e.message().find(c.says), std::string::npos) << c.plot << e.what();
  }
  // rlocus-only keys on an rlocus plot: their values are checked.
  const auto rlocus = [](const std::string& key) {
    try {
      std::string plot = "[[plot]]\ntype = \"rlocus\"\nfile = \"b.png\"\n";
      plot.append(key);
      ParseScenario(WithHead(plot), "bad.toml");
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError for " << key;
    return InputError("none");
  };
  EXPECT_EQ(rlocus("gains = [0.0, 1.0]\n").where().key, "plot[1].gains[0]");
  EXPECT_EQ(rlocus("window = [1.0, 2.0]\n").where().key, "plot[1].window");
  EXPECT_EQ(rlocus("window = { re = [-1.0, 1.0] }\n").where().key, "plot[1].window.im");
  EXPECT_EQ(rlocus("window = { re = [1.0, -1.0], im = [-1.0, 1.0] }\n").where().key,
            "plot[1].window.re");
  EXPECT_EQ(rlocus("window = { re = [-1.0, 1.0], im = [-1.0, 1.0], z = 1 }\n").where().key,
            "plot[1].window.z");
}

}  // namespace
}  // namespace locus
