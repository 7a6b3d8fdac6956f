// design.yaml round trip: every double comes back bit for bit; a damaged
// file is an error naming its line.
#include <gtest/gtest.h>

#include <filesystem>

#include "upright/design_file.hpp"
#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;

DesignFile sample() {
  DesignFile d;
  d.tool_version = "0.1.0";
  d.robot = "seed-robot";
  d.spec_path = "models/seed-robot.yaml";
  d.spec_sha256 = "abc123";
  d.gains.angle_kp = 31.415926535897931;
  d.gains.angle_ki = 1.0 / 3.0;
  d.gains.speed_kp = 1e-17;
  d.metrics.nominal.push_back({"push", "nominal", 0.8123456789, 0.1, 0.2, 12345.678, 99.5, 0.7});
  d.metrics.iterations = 42;
  d.metrics.phase_margin_deg = 45.25;
  return d;
}

TEST(DesignFile, RoundTripsExactly) {
  const auto path = (std::filesystem::temp_directory_path() / "upright-design-test.yaml").string();
  write_design_file(path, sample());
  const DesignFile back = read_design_file(path);
  EXPECT_EQ(back.robot, "seed-robot");
  EXPECT_EQ(back.gains.angle_kp, sample().gains.angle_kp);
  EXPECT_EQ(back.gains.angle_ki, 1.0 / 3.0);
  EXPECT_EQ(back.gains.speed_kp, 1e-17);
  ASSERT_EQ(back.metrics.nominal.size(), 1u);
  EXPECT_EQ(back.metrics.nominal[0].settling_time_s, 0.8123456789);
  EXPECT_EQ(back.metrics.iterations, 42);
  EXPECT_EQ(design_file_yaml(back), design_file_yaml(sample())) << "not deterministic";
  std::filesystem::remove(path);
}

TEST(DesignFile, DamagedFileNamesTheLine) {
  std::string text = design_file_yaml(sample());
  const size_t at = text.find("angle_ki:");
  text.replace(at, 9, "angle_kj:");
  const auto path = (std::filesystem::temp_directory_path() / "upright-design-bad.yaml").string();
  write_file_atomically(path, text);
  try {
    read_design_file(path);
    FAIL();
  } catch (const SpecError& e) {
    bool named = false;
    for (const auto& d : e.diagnostics()) named |= d.key_path == "gains.angle_kj" && d.line > 1;
    EXPECT_TRUE(named) << e.what();
  }
  std::filesystem::remove(path);
}

DesignFile with_bands() {
  DesignFile d = sample();
  int low = 10;
  for (const char* name : kRuntimeGainNames) d.live_tuning_bands.push_back({name, low++, 150});
  return d;
}

// Reads `text` as a design file; the diagnostics' key paths, or "" when it reads.
std::string read_problems(const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / "upright-design-bands.yaml").string();
  write_file_atomically(path, text);
  std::string keys;
  try {
    read_design_file(path);
  } catch (const SpecError& e) {
    for (const auto& d : e.diagnostics()) keys += d.key_path + " ";
  }
  std::filesystem::remove(path);
  return keys;
}

TEST(DesignFile, LiveTuningBandsRoundTripAndAFileWithoutThemReadsAsNone) {
  const auto path = (std::filesystem::temp_directory_path() / "upright-design-bands.yaml").string();
  write_design_file(path, with_bands());
  const DesignFile back = read_design_file(path);
  ASSERT_EQ(back.live_tuning_bands.size(), 5u);
  EXPECT_EQ(back.live_tuning_bands[2].gain, "angle_kp");
  EXPECT_EQ(back.live_tuning_bands[2].low_percent, 12);
  EXPECT_EQ(back.live_tuning_bands[2].high_percent, 150);
  EXPECT_TRUE(read_design_file((write_design_file(path, sample()), path)).live_tuning_bands.empty());
  std::filesystem::remove(path);
}

TEST(DesignFile, ABandThatLeavesOutTheTunedValueNamesTheGain) {
  std::string text = design_file_yaml(with_bands());
  const size_t at = text.find("angle_kd: {low: 14, high: 150}");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 30, "angle_kd: {low: 14, high: 90}");
  EXPECT_NE(read_problems(text).find("live_tuning_band_percent.angle_kd"), std::string::npos);
}

}  // namespace
