// The verification stamp beside a HEX: a matching stamp lets `upright flash`
// write it; a missing stamp, a stage not passed, or any stamped file changed
// since is a refusal naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"
#include "upright/verification_stamp.hpp"

namespace upright::avr {
namespace {

namespace fs = std::filesystem;

// A robot's files in a scratch folder: spec, design, generated sources, HEX.
class StampTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(UPRIGHT_TEST_BUILD_DIR) / "stamp" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "generated");
    spec_text_ = read_file(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
    for (const char* name : {"design.yaml", "controller.hpp", "controller.cpp", "params.hpp", "manifest.json"})
      write_file_atomically((dir_ / "generated" / name).string(), std::string("// ") + name + "\n");
    write_file_atomically(hex().string(), ":00000001FF\n");
  }
  fs::path hex() const { return dir_ / "firmware.hex"; }
  std::vector<StampedFile> now(const std::string& spec_text) const {
    return stamped_files(parse_spec(spec_text, "seed-robot.yaml"), dir_ / "generated" / "design.yaml",
                         dir_ / "generated", hex());
  }
  void stamp(std::vector<std::string> stages = stages_a_flash_needs()) const {
    VerificationStamp s;
    s.tool_version = "test";
    s.robot = "seed-robot";
    s.stages_passed = std::move(stages);
    s.files = now(spec_text_);
    write_stamp(s, hex());
  }
  static std::string joined(const std::vector<std::string>& reasons) {
    std::string out;
    for (const std::string& r : reasons) out += r + "\n";
    return out;
  }

  fs::path dir_;
  std::string spec_text_;
};

TEST_F(StampTest, AMatchingStampLetsTheHexBeFlashed) {
  stamp();
  EXPECT_TRUE(flash_refusals(now(spec_text_), hex()).empty()) << joined(flash_refusals(now(spec_text_), hex()));
}

TEST_F(StampTest, NoStampIsARefusalNamingIt) {
  const std::vector<std::string> reasons = flash_refusals(now(spec_text_), hex());
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_NE(reasons.front().find(stamp_path(hex()).string()), std::string::npos) << reasons.front();
}

TEST_F(StampTest, EachChangedFileIsNamed) {
  stamp();
  write_file_atomically(hex().string(), ":00000001FE\n");
  write_file_atomically((dir_ / "generated" / "params.hpp").string(), "// edited\n");
  const std::string edited_spec = spec_text_ + "\n# a comment is a change of the spec's bytes\n";
  const std::string reasons = joined(flash_refusals(now(edited_spec), hex()));
  EXPECT_NE(reasons.find("the hex "), std::string::npos) << reasons;
  EXPECT_NE(reasons.find("the generated params.hpp "), std::string::npos) << reasons;
  EXPECT_NE(reasons.find("the spec "), std::string::npos) << reasons;
  EXPECT_EQ(reasons.find("design"), std::string::npos) << "the design did not change: " << reasons;
}

TEST_F(StampTest, AStageNotPassedIsNamed) {
  std::vector<std::string> stages = stages_a_flash_needs();
  stages.erase(std::find(stages.begin(), stages.end(), "verify pil"));
  stamp(stages);
  const std::vector<std::string> reasons = flash_refusals(now(spec_text_), hex());
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_NE(reasons.front().find("'verify pil'"), std::string::npos) << reasons.front();
}

TEST_F(StampTest, AMissingFileAndACorruptStampAreRefusals) {
  stamp();
  fs::remove(dir_ / "generated" / "controller.cpp");
  EXPECT_NE(joined(flash_refusals(now(spec_text_), hex())).find("controller.cpp"), std::string::npos);
  write_file_atomically(stamp_path(hex()).string(), "files: [unclosed\n");
  const std::vector<std::string> reasons = flash_refusals(now(spec_text_), hex());
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_NE(reasons.front().find("not a verification stamp"), std::string::npos) << reasons.front();
}

}  // namespace
}  // namespace upright::avr
