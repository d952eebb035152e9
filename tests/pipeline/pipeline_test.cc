// pipeline/ without simulating a whole locale: the batch runner's refusal of broken scenario
// files (nothing simulated, no summary), the WAV sinks of the signal synthesis, and
// SimulateToLog's refusal of an existing log (left untouched).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/batch.h"
#include "pipeline/proprio_sinks.h"
#include "pipeline/simulate.h"
#include "scenarios/scenario.h"
#include "triallog/wav.h"

namespace lagr::pipeline {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("lagr_pipeline_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

TEST(BatchTest, BrokenScenarioFilesStopTheBatchBeforeAnySimulation) {
  TempDir tmp;
  const fs::path bad = tmp.path / "bad.yaml";
  std::ofstream(bad) << "name: x\nno_such_key: 1\n";
  const std::string good = std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  const fs::path out = tmp.path / "out";
  const BatchResult r =
      RunBatch({good, bad.string(), (tmp.path / "missing.yaml").string()}, out.string(), 2, false);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.load_errors.size(), 2u);
  EXPECT_NE(r.load_errors[0].find("bad.yaml"), std::string::npos) << r.load_errors[0];
  EXPECT_NE(r.load_errors[1].find("missing.yaml"), std::string::npos) << r.load_errors[1];
  EXPECT_TRUE(r.summary.empty());
  EXPECT_FALSE(fs::exists(out)) << "a batch with broken files simulated something";
}

// The sinks hand each signal's blocks to its own WAV, in order, at the signal's rate.
TEST(WavSinksTest, BlocksArriveInOrderInTheSignalsWav) {
  TempDir tmp;
  const auto make = WavSinks((tmp.path / "proprio").string());
  auto a = make("a", 8000);
  auto b = make("b", 400);
  std::vector<float> x(1000), y(30);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.01f * i) * 0.5f;
  for (size_t i = 0; i < y.size(); ++i) y[i] = -0.01f * i;
  a->Write({x.begin(), x.begin() + 600});
  b->Write(y);
  a->Write({x.begin() + 600, x.end()});
  a->Close();
  b->Close();
  triallog::WavReader ra((tmp.path / "proprio" / "a.wav").string());
  EXPECT_EQ(ra.header().rate_hz, 8000);
  EXPECT_TRUE(ra.header().is_float32);
  EXPECT_EQ(ra.ReadAll(), x);
  triallog::WavReader rb((tmp.path / "proprio" / "b.wav").string());
  EXPECT_EQ(rb.header().rate_hz, 400);
  EXPECT_EQ(rb.ReadAll(), y);
}

TEST(SimulateTest, RefusesAnExistingLogAndLeavesItUntouched) {
  TempDir tmp;
  const fs::path dir = tmp.path / "log";
  fs::create_directories(dir);
  std::ofstream(dir / "trial.yaml") << "kept\n";
  const auto sc =
      scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml");
  try {
    SimulateToLog(sc, nullptr, dir.string(), /*overwrite=*/false);
    ADD_FAILURE() << "an existing log was replaced";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already exists (pass --force to replace it)"),
              std::string::npos)
        << e.what();
  }
  std::ifstream in(dir / "trial.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "kept\n");
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(tmp.path)) entries += !e.path().empty();
  EXPECT_EQ(entries, 1u) << "a temporary folder was left beside the log";
}

}  // namespace
}  // namespace lagr::pipeline
