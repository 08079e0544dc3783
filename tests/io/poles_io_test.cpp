// The pole/zero writers (locus/io/poles_io.hpp) on G = 5 s^2/(s^2 + 6 s + 25) e^(-0.25 s):
// zero/pole/gain gain 5, poles -3 +- 4j (|r| = 5, zeta = 0.6), a double zero at 0.
#include "locus/io/poles_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "margins_test_util.hpp"

namespace locus {
namespace {

using testing::Tf;

Root MakeRoot(Complex value, int multiplicity = 1) {
  Root r;
  r.value = value;
  r.multiplicity = multiplicity;
  return r;
}

TEST(PolesIo, JsonRepeatsRootsByMultiplicity) {
  const TransferFunction g = Tf({5, 0, 0}, {1, 6, 25}, 0.25);
  const RootsResult poles = g.Den().Roots();
  const RootsResult zeros = g.Num().Roots();
  const nlohmann::json j = io::PolesToJson(g, poles, zeros);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_EQ(j.at("gain").get<double>(), 5.0);
  EXPECT_EQ(j.at("delay_s").get<double>(), 0.25);
  ASSERT_EQ(j.at("poles").size(), 2u);
  double im_sum = 0.0;
  for (const auto& p : j.at("poles")) {
    EXPECT_NEAR(p.at("re").get<double>(), -3.0, 1e-14);
    EXPECT_NEAR(std::abs(p.at("im").get<double>()), 4.0, 1e-14);
    im_sum += p.at("im").get<double>();
  }
  EXPECT_NEAR(im_sum, 0.0, 1e-14);      // a conjugate pair
  ASSERT_EQ(j.at("zeros").size(), 2u);  // s^2: the zero at 0 twice
  for (const auto& z : j.at("zeros")) {
    EXPECT_EQ(z.at("re").get<double>(), 0.0);
    EXPECT_EQ(z.at("im").get<double>(), 0.0);
  }
}

TEST(PolesIo, CsvHasOneRowPerDistinctRoot) {
  RootsResult poles;
  poles.roots = {MakeRoot({-3.0, 4.0}), MakeRoot({-3.0, -4.0})};
  RootsResult zeros;
  zeros.roots = {MakeRoot({0.0, 0.0}, 2)};
  // |-3 + 4j| = 5 exactly; zeta = 3/5 = 0.6, which is 0.59999999999999998 to 17 digits; no zeta
  // for the root at 0.
  EXPECT_EQ(io::PolesCsv(poles, zeros),
            "kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity\n"
            "pole,-3,4,5,0.59999999999999998,1\n"
            "pole,-3,-4,5,0.59999999999999998,1\n"
            "zero,0,0,0,,2\n");
  EXPECT_EQ(io::PolesCsv({}, {}), "kind,re_1_s,im_rad_s,wn_rad_s,zeta,multiplicity\n");
}

TEST(PolesIo, CsvOfComputedRootsReadsBack) {
  const TransferFunction g = Tf({5, 0, 0}, {1, 6, 25});
  const std::string csv = io::PolesCsv(g.Den().Roots(), g.Num().Roots());
  // Two pole rows, one zero row (multiplicity 2).
  std::size_t lines = 0;
  for (char c : csv) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 4u) << csv;
  EXPECT_NE(csv.find("\nzero,0,0,0,,2\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("pole,-3"), csv.find('\n') + 1) << csv;
}

}  // namespace
}  // namespace locus
