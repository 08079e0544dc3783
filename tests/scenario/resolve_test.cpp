// The model resolver (locus/scenario/resolve.hpp): each MODEL form is recognised once, a
// scenario file is read once (the model still builds after the file is gone), and LoadModel /
// LoadAnyModel are the resolver's parse-then-build.
#include "locus/scenario/resolve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <string>

#include "locus/core/error.hpp"
#include "locus/scenario/sparse_model.hpp"

namespace locus {
namespace {

// A scenario file in a fresh temporary folder; removed by the caller's RemoveAll.
std::filesystem::path WriteScenario(const std::string& name, const std::string& text) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("locus_resolve_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + name);
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / (name + ".toml");
  std::ofstream(file) << text;
  return file;
}

TEST(Resolve, EachFormHasItsKind) {
  EXPECT_EQ(ParseModelSpec("hess-row6").kind, ModelSpec::Kind::kBuiltin);
  EXPECT_NE(ParseModelSpec("hess-row6").builtin, nullptr);
  EXPECT_EQ(ParseModelSpec("2/(s+1)").kind, ModelSpec::Kind::kExpression);
  const ModelSpec chain = ParseModelSpec("mass-chain:10,c=0.1,pilot=hess-row6");
  EXPECT_EQ(chain.kind, ModelSpec::Kind::kMassChain);
  EXPECT_TRUE(chain.IsSparse());
  ASSERT_TRUE(chain.chain.has_value());
  EXPECT_EQ(chain.chain->masses, 10);
  EXPECT_DOUBLE_EQ(chain.chain->damping_n_s_m, 0.1);
  EXPECT_EQ(chain.sparse_pilot, "hess-row6");
  EXPECT_EQ(chain.KindName(), "mass-chain");
  EXPECT_FALSE(ParseModelSpec("hess-row6").IsSparse());
}

TEST(Resolve, ScenarioFileIsReadOnce) {
  const auto file = WriteScenario("once", R"toml(
[parameters]
K = 2.0
[model]
expression = "K/(s+1)"
gain_name = "K"
)toml");
  const ModelSpec spec = ParseModelSpec(file.string());
  std::filesystem::remove_all(file.parent_path());  // later builds must not read it again
  ASSERT_EQ(spec.kind, ModelSpec::Kind::kScenarioFile);
  ASSERT_TRUE(spec.scenario.has_value());
  const ModelSource nominal = BuildModel(spec);
  // K/(s+1) at s = j: K / (1 + j), |.| = K / sqrt(2).
  EXPECT_NEAR(std::abs(nominal.loop.FrequencyResponse(1.0)), 2.0 / std::sqrt(2.0), 1e-15);
  const ModelSource changed = BuildModel(spec, {{"K", 3.0}});
  EXPECT_NEAR(std::abs(changed.loop.FrequencyResponse(1.0)), 3.0 / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(changed.nominal_gain, 3.0);
  EXPECT_THROW(BuildModel(spec, {{"nope", 1.0}}), InputError);
}

TEST(Resolve, LoadModelIsParseThenBuildAndRefusesSparseForms) {
  const ModelSource a = LoadModel("hess-row6", "MODEL", {{"K_e", 0.5}});
  const ModelSource b = BuildModel(ParseModelSpec("hess-row6"), {{"K_e", 0.5}});
  EXPECT_EQ(a.loop.ToString(), b.loop.ToString());
  EXPECT_EQ(a.gain_name, "K_e");
  EXPECT_DOUBLE_EQ(a.nominal_gain, 0.5);
  try {
    (void)LoadModel("mass-chain:4", "MODEL");
    ADD_FAILURE() << "LoadModel accepted a mass chain";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only `locus bode`, `locus margins`, `locus nyquist`"),
              std::string::npos)
        << e.what();
  }
  const auto file = WriteScenario("sparse", R"toml(
[model]
mass_chain = "4"
)toml");
  EXPECT_THROW((void)LoadModel(file.string(), "MODEL"), InputError);
  const ModelSource sparse = LoadAnyModel(file.string());
  std::filesystem::remove_all(file.parent_path());
  ASSERT_TRUE(sparse.sparse != nullptr);
  EXPECT_EQ(sparse.kind, "scenario-file");
  EXPECT_EQ(sparse.sparse->Plant().States(), 8);  // 4 masses, 2 states each
}

TEST(Resolve, MassChainParametersGoToTheChain) {
  const ModelSpec spec = ParseModelSpec("mass-chain:3");
  const ModelSource m = BuildModel(spec, {{"n", 5.0}});
  ASSERT_TRUE(m.sparse != nullptr);
  EXPECT_EQ(m.description, "mass chain of 5 masses (10 states)");
  EXPECT_THROW(BuildModel(spec, {{"K_e", 1.0}}), InputError);  // no pilot in series
}

TEST(Resolve, BadFormsNameTheInput) {
  try {
    (void)ParseModelSpec("mass-chain:x", "SCENARIO");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().input, "SCENARIO");
  }
  EXPECT_THROW((void)ParseModelSpec("no/such/file.toml"), InputError);
  EXPECT_THROW((void)BuildModel(ParseModelSpec("1/(s+")), InputError);
}

}  // namespace
}  // namespace locus
