// The sweep writers and the shard merge (locus/io/study_io.hpp): the exact CSV and JSON text of a
// hand-made two-point sweep (a value, a boolean, an infinite margin, an empty cell, an error that
// needs quoting), shards of it merged back, the merge's refusals, and shards of a real sweep of
// K/(s(s+1)(s+2)) merged into the bytes of the unsharded run.
#include "locus/io/study_io.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "locus/core/error.hpp"

namespace locus {
namespace {

using study::PointResult;
using study::SweepResult;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PointResult Row(std::size_t point, double k, std::vector<double> values, std::string error) {
  PointResult r;
  r.point = point;
  r.parameters = {k};
  r.values = std::move(values);
  r.error = std::move(error);
  return r;
}

// K = 1, 2 (K=1:2:2) with T = 0.5 fixed; point 1 failed with an error holding a comma, quotes
// and a newline.
SweepResult TwoPoints() {
  SweepResult r;
  r.scenario = "K/(s*(s+1))";
  r.delay_model = "exact";
  r.fixed = {{"T", 0.5}};
  r.grid = study::MakeGrid({study::ParseParameterAxis("K=1:2:2")});
  r.measures = {"phase_margin_deg", "closed_loop_stable"};
  r.parameter_columns = {"K"};
  r.measure_columns = {"phase_margin_deg", "closed_loop_stable"};
  r.first_point = 0;
  r.end_point = 2;
  r.rows = {Row(0, 1.0, {45.5, 1.0}, ""), Row(1, 2.0, {kInf, kNaN}, "bad, \"x\"\nline")};
  return r;
}

// Shard `index` of 2: point index - 1.
SweepResult Shard(int index) {
  SweepResult r = TwoPoints();
  r.shard_index = index;
  r.shard_count = 2;
  r.first_point = static_cast<std::size_t>(index - 1);
  r.end_point = static_cast<std::size_t>(index);
  r.rows = {r.rows[r.first_point]};
  return r;
}

const char* const kCsv =
    "K,phase_margin_deg,closed_loop_stable,point,error\n"
    "1,45.5,true,0,\n"
    "2,inf,,1,\"bad, \"\"x\"\" line\"\n";

const char* const kJson = R"json({
  "scenario": "K/(s*(s+1))",
  "delay_model": "exact",
  "fixed": {
    "T": 0.5
  },
  "parameters": [
    {
      "name": "K",
      "column": "K",
      "start": 1.0,
      "stop": 2.0,
      "count": 2,
      "spacing": "lin"
    }
  ],
  "measures": [
    "phase_margin_deg",
    "closed_loop_stable"
  ],
  "columns": [
    "phase_margin_deg",
    "closed_loop_stable"
  ],
  "grid_points": 2,
  "shard": {
    "index": 1,
    "count": 1,
    "first_point": 0,
    "end_point": 2
  },
  "rows": [
    {
      "point": 0,
      "parameters": {
        "K": 1.0
      },
      "values": {
        "phase_margin_deg": 45.5,
        "closed_loop_stable": true
      },
      "error": null
    },
    {
      "point": 1,
      "parameters": {
        "K": 2.0
      },
      "values": {
        "phase_margin_deg": null,
        "closed_loop_stable": null
      },
      "error": "bad, \"x\"\nline"
    }
  ]
}
)json";

TEST(StudyIo, CsvText) {
  EXPECT_EQ(io::SweepToCsv(TwoPoints()), kCsv);
}

TEST(StudyIo, CsvNumbersRoundTripAndNegativeInfinity) {
  SweepResult r = TwoPoints();
  r.rows = {Row(0, 0.1, {-kInf, 0.0}, "")};
  EXPECT_EQ(io::SweepToCsv(r),
            "K,phase_margin_deg,closed_loop_stable,point,error\n"
            "0.10000000000000001,-inf,false,0,\n");
}

TEST(StudyIo, JsonText) {
  EXPECT_EQ(io::SweepToJson(TwoPoints()), kJson);
}

TEST(StudyIo, JsonOfAShardSaysWhichPoints) {
  const nlohmann::json j = nlohmann::json::parse(io::SweepToJson(Shard(2)));
  EXPECT_EQ(j.at("grid_points"), 2);
  EXPECT_EQ(j.at("shard"),
            nlohmann::json({{"index", 2}, {"count", 2}, {"first_point", 1}, {"end_point", 2}}));
  ASSERT_EQ(j.at("rows").size(), 1u);
  EXPECT_EQ(j.at("rows")[0].at("point"), 1);
}

TEST(StudyIo, MergedShardsAreTheUnshardedOutput) {
  const std::vector<std::string> names = {"b", "a"};
  EXPECT_EQ(io::MergeSweepOutputs({io::SweepToCsv(Shard(2)), io::SweepToCsv(Shard(1))}, names),
            kCsv);
  EXPECT_EQ(io::MergeSweepOutputs({io::SweepToJson(Shard(2)), io::SweepToJson(Shard(1))}, names),
            kJson);
  // One shard holding everything merges to itself.
  EXPECT_EQ(io::MergeSweepOutputs({kCsv}, {"all"}), kCsv);
  EXPECT_EQ(io::MergeSweepOutputs({kJson}, {"all"}), kJson);
}

TEST(StudyIo, MergeRefusesWhatIsNotOneSweep) {
  const std::string csv1 = io::SweepToCsv(Shard(1)), csv2 = io::SweepToCsv(Shard(2));
  const std::string json1 = io::SweepToJson(Shard(1)), json2 = io::SweepToJson(Shard(2));
  EXPECT_THROW(io::MergeSweepOutputs({}, {}), InputError);
  EXPECT_THROW(io::MergeSweepOutputs({csv2}, {"b"}), InputError);   // point 0 missing
  EXPECT_THROW(io::MergeSweepOutputs({json1}, {"a"}), InputError);  // point 1 missing
  EXPECT_THROW(io::MergeSweepOutputs({csv1, csv1, csv2}, {"a", "a", "b"}), InputError);  // twice
  EXPECT_THROW(io::MergeSweepOutputs({json1, json1, json2}, {"a", "a", "b"}), InputError);
  EXPECT_THROW(io::MergeSweepOutputs({csv1, json2}, {"a", "b"}), InputError);  // mixed formats
  SweepResult other = Shard(2);
  other.parameter_columns = {"K2"};
  EXPECT_THROW(io::MergeSweepOutputs({csv1, io::SweepToCsv(other)}, {"a", "b"}), InputError);
  other = Shard(2);
  other.scenario = "K/s";
  EXPECT_THROW(io::MergeSweepOutputs({json1, io::SweepToJson(other)}, {"a", "b"}), InputError);
  EXPECT_THROW(io::MergeSweepOutputs({"x,y\n1,2\n"}, {"a"}), InputError);  // no point column
  EXPECT_THROW(io::MergeSweepOutputs({"{\"rows\": []}"}, {"a"}), InputError);
  try {
    io::MergeSweepOutputs({csv1, csv1, csv2}, {"a", "a2", "b"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

// Shards of a real sweep, in any order, merge into the bytes of the unsharded run.
TEST(StudyIo, ShardsOfARealSweepMergeIntoTheUnshardedRun) {
  const study::StudyTarget target = study::StudyTarget::Load("K/(s*(s+1)*(s+2))");
  const study::Grid grid = study::MakeGrid({study::ParseParameterAxis("K=0.5:9:10")});
  const std::vector<std::string> measures = {"phase_margin_deg", "closed_loop_stable"};
  const SweepResult all = study::RunSweep(target, grid, measures, {});
  std::vector<std::string> csv, json, names;
  for (int i = 3; i >= 1; --i) {
    study::SweepOptions o;
    o.shard_index = i;
    o.shard_count = 3;
    const SweepResult part = study::RunSweep(target, grid, measures, o);
    csv.push_back(io::SweepToCsv(part));
    json.push_back(io::SweepToJson(part));
    names.push_back("shard" + std::to_string(i));
  }
  EXPECT_EQ(io::MergeSweepOutputs(csv, names), io::SweepToCsv(all));
  EXPECT_EQ(io::MergeSweepOutputs(json, names), io::SweepToJson(all));
  EXPECT_THROW(io::MergeSweepOutputs({csv[0], csv[1]}, {"a", "b"}), InputError);
  EXPECT_THROW(io::MergeSweepOutputs({json[0], json[1]}, {"a", "b"}), InputError);
  // K = 0.5 is stable, K = 9 unstable (the locus crosses at K = 6).
  const std::string out = io::SweepToCsv(all);
  EXPECT_EQ(out.substr(0, out.find('\n')), "K,phase_margin_deg,closed_loop_stable,point,error");
  EXPECT_NE(out.find(",true,0,\n"), std::string::npos) << out;
  EXPECT_NE(out.find(",false,9,\n"), std::string::npos) << out;
}

}  // namespace
}  // namespace locus
