// The umbrella header compiles on its own with every warning (-Wshadow included) and gives the
// whole public API.
#include "locus/locus.hpp"

#include <gtest/gtest.h>

TEST(Umbrella, GivesThePublicApi) {
  const locus::TransferFunction g = locus::ParseTransferFunction("1/(s+1)");
  EXPECT_NEAR(std::abs(g.FrequencyResponse(1.0)), 1.0 / std::sqrt(2.0), 1e-15);
}
