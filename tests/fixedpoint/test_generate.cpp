// `upright generate`: deterministic, atomic, stale files named; the output
// holds to the generated-code contract and compiles for the ATmega328P.
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.hpp"
#include "upright/file_io.hpp"
#include "upright/generate_from_design.hpp"

namespace {

using namespace upright;
using namespace upright::fixedpoint;
namespace fs = std::filesystem;

GenerationInfo info() {
  GenerationInfo i;
  i.tool_version = "test";
  i.templates_dir = UPRIGHT_TEMPLATES_DIR;
  i.design_file = "design.yaml";
  i.design_sha256 = "0";
  return i;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(UPRIGHT_BINARY_DIR) / "fixedpoint-scratch" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

TEST(Generate, IsDeterministic) {
  const auto r = test::robot("seed-robot");
  const Generation a = generate(r.spec, r.gains, info());
  const Generation b = generate(r.spec, r.gains, info());
  ASSERT_EQ(a.files.size(), 4u);
  for (size_t i = 0; i < a.files.size(); ++i) EXPECT_EQ(a.files[i].text, b.files[i].text) << a.files[i].name;
}

TEST(Generate, WritesKeepsOtherFilesAndReportsStaleOnes) {
  const auto r = test::robot("seed-robot");
  const Generation g = generate(r.spec, r.gains, info());
  const fs::path out = scratch("seed");
  fs::create_directories(out);
  std::ofstream(out / "design.yaml") << "kept";
  EXPECT_EQ(stale_files(out.string(), g.files).size(), 4u);
  write_generated(out.string(), g.files);
  EXPECT_TRUE(stale_files(out.string(), g.files).empty());
  EXPECT_EQ(read_file(out / "design.yaml"), "kept");
  std::ofstream(out / "params.hpp", std::ios::app) << "// edited\n";
  const auto stale = stale_files(out.string(), g.files);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_NE(stale[0].find("params.hpp"), std::string::npos);
}

// The static sources are not copied, but the manifest holds their sha256:
// an edit to one makes every robot's generated folder stale.
TEST(Generate, AChangedStaticSourceMakesTheManifestStale) {
  const auto r = test::robot("seed-robot");
  const fs::path templates = scratch("static-templates");
  fs::copy(UPRIGHT_TEMPLATES_DIR, templates, fs::copy_options::recursive);
  std::ofstream(static_dir(templates) / static_file_names().front(), std::ios::app) << "// edited\n";
  GenerationInfo edited = info();
  edited.templates_dir = templates.string();
  const Generation before = generate(r.spec, r.gains, info()), after = generate(r.spec, r.gains, edited);
  for (size_t i = 0; i < before.files.size(); ++i)
    EXPECT_EQ(before.files[i].text == after.files[i].text, before.files[i].name != "manifest.json") << before.files[i].name;
}

TEST(Generate, FailureLeavesTheOldFiles) {
  const auto r = test::robot("seed-robot");
  const Generation g = generate(r.spec, r.gains, info());
  const fs::path out = scratch("atomic");
  write_generated(out.string(), g.files);
  const std::string before = read_file(out / "controller.cpp");
  // A missing template fails before anything is written.
  GenerationInfo bad = info();
  bad.templates_dir = (out / "no-templates").string();
  EXPECT_THROW(generate(r.spec, r.gains, bad), std::runtime_error);
  // A design that misses its budget fails in the analysis.
  RobotSpec tight = r.spec;
  tight.fixed_point.step_rate_error_budget_hz = 1e-4;
  EXPECT_THROW(generate(tight, r.gains, info()), FixedPointError);
  EXPECT_EQ(read_file(out / "controller.cpp"), before);
  EXPECT_FALSE(fs::exists(out.parent_path() / ".atomic.new"));
}

TEST(Generate, CommittedOutputIsFresh) {
  for (const char* name : {"seed-robot", "dc-encoder-robot"}) {
    const auto r = test::robot(name);
    const std::string design = test::repo(std::string("generated/") + name + "/design.yaml");
    const Generation g = generate_from_design(r.spec, design, info().templates_dir, UPRIGHT_VERSION_STRING);
    EXPECT_TRUE(stale_files(test::repo(std::string("generated/") + name), g.files).empty())
        << name << ": run upright generate models/" << name << ".yaml";
  }
}

// The contract of ARCHITECTURE.md, on the committed sources and the static
// ones they are compiled with.
TEST(Generate, SourcesUseOnlyStdintAndNoFloatingPoint) {
  std::vector<std::string> paths;
  for (const char* name : {"seed-robot", "dc-encoder-robot"})
    for (const char* file : {"controller.hpp", "controller.cpp", "params.hpp"})
      paths.push_back(std::string("generated/") + name + "/" + file);
  for (const std::string& file : static_file_names()) paths.push_back("templates/static/" + file);
  for (const std::string& file : paths) {
    const std::string text = read_file(test::repo(file));
    std::string code;  // without // comments
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) code += line.substr(0, line.find("//")) + "\n";
    EXPECT_FALSE(std::regex_search(code, std::regex(R"(\b(float|double|long double)\b)"))) << file;
    EXPECT_FALSE(std::regex_search(code, std::regex(R"(\b(new|malloc|free|delete)\b)"))) << file;
    EXPECT_FALSE(std::regex_search(code, std::regex(R"(\d\.\d|\de[-+]?\d)"))) << file;
    std::smatch m;
    std::string rest = code;
    while (std::regex_search(rest, m, std::regex(R"(#include\s*[<"]([^>"]+)[>"])"))) {
      const std::string inc = m[1];
      const auto& statics = static_file_names();
      EXPECT_TRUE(inc == "stdint.h" || inc == "params.hpp" || inc == "controller.hpp" ||
                  std::find(statics.begin(), statics.end(), inc) != statics.end())
          << file << ": " << inc;
      rest = m.suffix();
    }
  }
}

TEST(Generate, CompilesForTheAtmega328p) {
  for (const char* name : {"seed-robot", "dc-encoder-robot"}) {
    const fs::path obj = scratch(std::string(name) + ".o");
    const std::string cmd = std::string(UPRIGHT_AVR_GXX) +
                            " -mmcu=atmega328p -std=gnu++14 -Os -Wall -Wextra -Werror -I" +
                            static_dir(UPRIGHT_TEMPLATES_DIR).string() + " -c " +
                            test::repo(std::string("generated/") + name + "/controller.cpp") + " -o " + obj.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_TRUE(fs::exists(obj));
  }
}

}  // namespace
