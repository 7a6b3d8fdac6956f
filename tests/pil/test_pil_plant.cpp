// `upright pil SPEC --plant TRUTH`: the firmware built from SPEC runs on the
// robot of another spec, as on a real robot whose body differs from its
// spec. Let go unheld from 10 deg the firmware never arms and the robot
// falls; it comes to rest where its chassis top meets the floor, at
// acos(-R / H) with H twice the CoM height: the truth's, not the spec's.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "pil_test_support.hpp"
#include "upright/file_io.hpp"

namespace upright::test {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::temp_directory_path() / "upright-pil-plant-test";

int run_command(const std::string& arguments) {
  fs::create_directories(kDir);
  const std::string command = std::string(UPRIGHT_EXE) + " pil " + UPRIGHT_SEED_SPEC + " --build-dir " +
                              (kDir / "build").string() + " " + arguments + " > " + (kDir / "out.txt").string() + " 2>&1";
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The tilt of the CSV's last row, degrees.
double resting_tilt_deg(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return std::stod(last.substr(last.find(',') + 1));
}

TEST(PilPlant, TheFirmwareOfOneSpecRunsOnTheBodyOfAnother) {
  const RobotSpec spec = seed_spec();
  std::string text = read_file(UPRIGHT_SEED_SPEC);
  const std::string key = "com_height_m: ";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const double truth_com_m = 2 * spec.body.com_height_m;
  text.replace(at + key.size(), text.find(' ', at + key.size()) - (at + key.size()), std::to_string(truth_com_m));
  const fs::path truth = kDir / "taller.yaml";
  fs::create_directories(kDir);
  std::ofstream(truth) << text;

  const std::string fall = "--unheld --initial-tilt-deg 10 --seconds 3 --csv ";
  EXPECT_EQ(run_command(fall + (kDir / "spec.csv").string()), 1);  // it falls
  EXPECT_EQ(run_command(fall + (kDir / "truth.csv").string() + " --plant " + truth.string()), 1);
  const double r = spec.wheels.radius_m();
  EXPECT_NEAR(resting_tilt_deg(kDir / "spec.csv"), degrees_from_radians(std::acos(-r / (2 * spec.body.com_height_m))), 0.2);
  EXPECT_NEAR(resting_tilt_deg(kDir / "truth.csv"), degrees_from_radians(std::acos(-r / (2 * truth_com_m))), 0.2);
}

TEST(PilPlant, ABodyWithAnotherActuatorIsRefused) {
  EXPECT_EQ(run_command(std::string("--seconds 1 --plant ") + UPRIGHT_DC_SPEC), 2);
}

}  // namespace
}  // namespace upright::test
