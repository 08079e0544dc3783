// The frequency-response data reader (frd_csv.hpp): the three column sets, `locus measure --csv`
// columns chosen by name, and every refusal naming the file and line.
#include "locus/scenario/frd_csv.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "locus/core/error.hpp"
#include "locus/scenario/resolve.hpp"

namespace locus {
namespace {

// The message of the InputError `f` throws ("" when none).
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrdCsv, ThreeColumnSetsGiveTheSameResponse) {
  // L(j1) = -j (|L| = 1, -90 deg), L(j2) = -0.5 (0.5, -180 deg).
  const FrequencyResponseData db = ParseFrdCsv(
      "omega_rad_s,magnitude_db,phase_deg\n1,0,-90\n2,-6.0205999132796239,-180\n", "a.csv");
  const FrequencyResponseData lin =
      ParseFrdCsv("# comment\n\nomega_rad_s,magnitude,phase_deg\n1,1,-90\n2,0.5,-180\n", "b.csv");
  const FrequencyResponseData ri = ParseFrdCsv("omega_rad_s,re,im\n1,0,-1\n2,-0.5,0\n", "c.csv");
  for (const FrequencyResponseData* d : {&db, &lin, &ri}) {
    ASSERT_EQ(d->Size(), 2u);
    EXPECT_NEAR(d->magnitude_db[0], 0.0, 1e-15);
    EXPECT_NEAR(d->magnitude_db[1], 20.0 * std::log10(0.5), 1e-14);
    EXPECT_NEAR(d->phase_deg[0], -90.0, 1e-13);
    EXPECT_NEAR(d->phase_deg[1], -180.0, 1e-13);  // re, im: unwrapped from -90 (not +180)
    EXPECT_NEAR(d->response[1].real(), -0.5, 1e-15);
  }
  EXPECT_EQ(ri.name, "c.csv");
}

const char* kMeasure =
    "omega_rad_s,pilot_measured_db,pilot_model_db,pilot_measured_deg,pilot_model_deg,"
    "open_loop_measured_db,open_loop_model_db,open_loop_measured_deg,open_loop_model_deg,"
    "remnant_share\n"
    "0.5,1,2,-10,-11,12,13,-100,-101,0.01\n"
    "1,0.5,1.5,-20,-21,6,7,-120,-121,0.02\n";

TEST(FrdCsv, MeasureColumnsChosenByName) {
  const FrequencyResponseData d = ParseFrdCsv(kMeasure, "m.csv", "open_loop_model");
  EXPECT_EQ(d.name, "m.csv, column open_loop_model");
  EXPECT_EQ(d.magnitude_db, (std::vector<double>{13.0, 7.0}));
  EXPECT_EQ(d.phase_deg, (std::vector<double>{-101.0, -121.0}));
  const FrequencyResponseData p = ParseFrdCsv(kMeasure, "m.csv", "pilot_measured");
  EXPECT_EQ(p.magnitude_db, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(FrdColumnNames({"omega_rad_s", "x_db", "x_deg", "y_re", "y_im", "z_db"}),
            (std::vector<std::string>{"x", "y"}));
  const std::string none = ErrorOf([] { (void)ParseFrdCsv(kMeasure, "m.csv"); });
  EXPECT_NE(none.find("m.csv:1"), std::string::npos) << none;
  EXPECT_NE(none.find("--column"), std::string::npos) << none;
  EXPECT_NE(none.find("open_loop_measured, open_loop_model, pilot_measured, pilot_model"),
            std::string::npos)
      << none;
  const std::string unknown = ErrorOf([] { (void)ParseFrdCsv(kMeasure, "m.csv", "pilot"); });
  EXPECT_NE(unknown.find("m.csv:1, key '--column' ('pilot')"), std::string::npos) << unknown;
}

TEST(FrdCsv, BadRowsNamedByLine) {
  struct Case {
    const char* text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"omega_rad_s,phase_deg\n1,0\n2,0\n", "x.csv:1", "no response columns"},
      {"w,magnitude_db,phase_deg\n1,0,0\n", "x.csv:1", "no column omega_rad_s"},
      {"omega_rad_s,re,im\n1,1,0\n", "x.csv:1", "at least two rows"},
      {"omega_rad_s,re,im\n", "x.csv:1", "at least two rows"},
      {"", "x.csv", "empty"},
      {"omega_rad_s,re,im\n1,1,0\n1,1,0\n", "x.csv:3, key 'omega_rad_s'", "duplicate"},
      {"omega_rad_s,re,im\n2,1,0\n1,1,0\n", "x.csv:3, key 'omega_rad_s'", "increase"},
      {"omega_rad_s,re,im\n0,1,0\n1,1,0\n", "x.csv:2, key 'omega_rad_s'", "> 0"},
      {"omega_rad_s,re,im\n-1,1,0\n1,1,0\n", "x.csv:2, key 'omega_rad_s'", "> 0"},
      {"omega_rad_s,re,im\n1,nan,0\n2,1,0\n", "x.csv:2, key 're' ('nan')", "finite"},
      {"omega_rad_s,re,im\n1,1,0\n2,1e999,0\n", "x.csv:3, key 're'", "finite"},
      {"omega_rad_s,re,im\n1,1,0\n2,1\n", "x.csv:3", "expected 3"},
      {"omega_rad_s,re,im\n1,1,0\n2,0,0\n", "x.csv:3, key 're'", "is 0"},
      {"omega_rad_s,magnitude,phase_deg\n1,1,0\n2,0,0\n", "x.csv:3, key 'magnitude'", "> 0"},
      {"omega_rad_s,re,im,re\n1,1,0,1\n", "x.csv:1, key 're'", "twice"},
      {"omega_rad_s,re,im,magnitude_db,phase_deg\n1,1,0,0,0\n", "x.csv:1", "more than one"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { (void)ParseFrdCsv(c.text, "x.csv"); });
    EXPECT_NE(e.find(c.where), std::string::npos) << c.text << " -> " << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << c.text << " -> " << e;
  }
}

TEST(FrdCsv, ScenarioFrdResolvedAgainstItsFolder) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("locus_frd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "loop.csv") << kMeasure;
  std::ofstream(dir / "s.toml") << "[model]\nfrd = \"loop.csv\"\ncolumn = \"open_loop_measured\"\n"
                                   "open_loop_rhp_poles = 0\n";
  std::ofstream(dir / "bad.toml") << "[model]\nfrd = \"loop.csv\"\ngain = 2\n";
  const ModelSpec spec = ParseModelSpec((dir / "s.toml").string());
  ASSERT_TRUE(spec.IsFrd());
  const FrequencyResponseData d = LoadFrdModel(spec);
  EXPECT_EQ(d.magnitude_db, (std::vector<double>{12.0, 6.0}));
  EXPECT_EQ(d.open_loop_rhp_poles, 0);
  EXPECT_EQ(LoadFrdModel(spec, "pilot_model", 2).open_loop_rhp_poles, 2);
  const std::string refused = ErrorOf([&] { (void)BuildModel(spec); });
  EXPECT_NE(refused.find("only `locus bode`"), std::string::npos) << refused;
  const std::string bad = ErrorOf([&] { (void)ParseModelSpec((dir / "bad.toml").string()); });
  EXPECT_NE(bad.find("bad.toml:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("model.gain"), std::string::npos) << bad;
  const ModelSpec csv = ParseModelSpec((dir / "loop.csv").string());
  EXPECT_EQ(csv.kind, ModelSpec::Kind::kFrd);
  EXPECT_EQ(LoadFrdModel(csv, "pilot_model").magnitude_db, (std::vector<double>{2.0, 1.5}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace locus
