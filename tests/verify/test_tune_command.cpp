// `upright tune` on the seed robot as a user runs it: the plant check passes
// and the design it writes is the committed one, byte for byte.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "upright/file_io.hpp"

namespace {

namespace fs = std::filesystem;
using upright::read_file;

int run_in_source_dir(const std::string& args, const fs::path& log) {
  const std::string command = "cd " + std::string(UPRIGHT_SOURCE_DIR) + " && " + UPRIGHT_BINARY + " " + args + " >" +
                              log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(TuneCommand, SeedDesignPassesThePlantCheckAndIsTheCommittedOne) {
  const fs::path out = fs::path(UPRIGHT_TEST_SCRATCH) / "tune_seed";
  fs::remove_all(out);
  fs::create_directories(out / "seed-robot");
  const fs::path log = out / "tune.log";
  ASSERT_EQ(run_in_source_dir("tune models/seed-robot.yaml --generated " + out.string(), log), 0) << read_file(log);
  const std::string printed = read_file(log);
  EXPECT_NE(printed.find("plant check: MIL and SIL meet every requirement at every corner"), std::string::npos)
      << printed;
  EXPECT_EQ(read_file(out / "seed-robot" / "design.yaml"),
            read_file(fs::path(UPRIGHT_SOURCE_DIR) / "generated" / "seed-robot" / "design.yaml"));
}

TEST(TuneCommand, AnUnknownPlantCheckLevelIsBadInput) {
  const fs::path out = fs::path(UPRIGHT_TEST_SCRATCH) / "tune_bad_level";
  fs::remove_all(out);
  fs::create_directories(out);
  EXPECT_EQ(run_in_source_dir("tune models/seed-robot.yaml --plant-check pil --generated " + out.string(),
                              out / "tune.log"),
            2);
  EXPECT_FALSE(fs::exists(out / "seed-robot" / "design.yaml"));
}

}  // namespace
