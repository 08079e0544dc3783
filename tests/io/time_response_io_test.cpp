// The time-response and damp writers (locus/io/time_response_io.hpp, damp_io.hpp) against
// hand-derived values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "locus/io/damp_io.hpp"
#include "locus/io/time_response_io.hpp"

namespace locus::io {
namespace {

TEST(TimeResponseIo, JsonAndCsvOfAStepResponse) {
  sim::TimeResponse r;
  r.time_s = {0.0, 0.5, 1.0};
  r.response = {0.0, 0.25, 0.75};
  r.step_s = 0.5;
  r.delay_steps = 1;
  r.method = "m";
  r.info.steady_state = 1.0;
  r.info.peak = 0.75;
  r.info.peak_time_s = 1.0;
  r.info.rise_time_s = 0.7;
  // settling_time_s stays NaN: not settled in the run -> null
  const nlohmann::json j =
      TimeResponseToJson(r, {.kind = "step", .model = "x", .closed_loop = true, .gain = 2.0});
  EXPECT_EQ(j["time_s"], nlohmann::json::parse("[0.0, 0.5, 1.0]"));
  EXPECT_EQ(j["response"][1], 0.25);
  EXPECT_EQ(j["info"]["steady_state"], 1.0);
  EXPECT_EQ(j["info"]["rise_time_s"], 0.7);
  EXPECT_TRUE(j["info"]["settling_time_s"].is_null());
  EXPECT_TRUE(j["closed_loop"].get<bool>());
  EXPECT_EQ(j["gain"], 2.0);
  EXPECT_FALSE(j.contains("input"));
  EXPECT_EQ(TimeResponseCsv(r, false), "time_s,response\n0,0\n0.5,0.25\n1,0.75\n");
  // impulse: no rise or settling fields
  const nlohmann::json k = TimeResponseToJson(r, {.kind = "impulse"});
  EXPECT_FALSE(k["info"].contains("rise_time_s"));
  EXPECT_TRUE(k["info"].contains("peak_time_s"));
  r.input = {1.0, 1.0, 1.0};
  EXPECT_EQ(TimeResponseCsv(r, true), "time_s,u,response\n0,1,0\n0.5,1,0.25\n1,1,0.75\n");
  EXPECT_EQ(TimeResponseToJson(r, {.kind = "lsim"})["input"][2], 1.0);
}

TEST(DampIo, MatlabConventions) {
  // -3 +- 4j: wn 5, zeta 0.6, tau 1/3, damped 4; 0: zeta -1 (MATLAB), tau inf; 2: unstable,
  // zeta -1, tau -0.5.
  const std::vector<DampEntry> t = DampTable({{-3.0, -4.0}, {0.0, 0.0}, {2.0, 0.0}, {-3.0, 4.0}});
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].wn_rad_s, 0.0);
  EXPECT_EQ(t[0].zeta, -1.0);
  EXPECT_TRUE(std::isinf(t[0].time_constant_s));
  EXPECT_EQ(t[1].pole, std::complex<double>(2.0, 0.0));
  EXPECT_EQ(t[1].zeta, -1.0);
  EXPECT_EQ(t[1].time_constant_s, -0.5);
  EXPECT_EQ(t[2].pole, std::complex<double>(-3.0, -4.0));
  EXPECT_EQ(t[3].wn_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(t[3].zeta, 0.6);
  EXPECT_DOUBLE_EQ(t[3].time_constant_s, 1.0 / 3.0);
  EXPECT_EQ(t[3].damped_frequency_rad_s, 4.0);
  const nlohmann::json j = DampToJson(t);
  EXPECT_TRUE(j["poles"][0]["time_constant_s"].is_null());
  EXPECT_EQ(DampCsv({t[3]}),
            "re_1_s,im_rad_s,wn_rad_s,zeta,time_constant_s,damped_frequency_rad_s\n"
            "-3,4,5,0.59999999999999998,0.33333333333333331,4\n");
}

}  // namespace
}  // namespace locus::io
