// The report page (labels report and closed_loop): built from a short MIL run
// of the seed robot, the loop model's Bode plot and the fixed-point plan,
// written atomically, self-contained, and rendered by headless Chromium into
// a screenshot that must not be blank.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include "upright/design_file.hpp"
#include "upright/report.hpp"
#include "upright/report_collect.hpp"
#include "upright/scenarios.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(UPRIGHT_TEST_SCRATCH) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A report of the seed robot from a 1.5 s MIL run of its push scenario.
const report::ReportData& short_report() {
  static const report::ReportData data = [] {
    const RobotSpec spec = load_spec(UPRIGHT_SEED_SPEC);
    const DesignFile design_file = read_design_file(UPRIGHT_SEED_DESIGN);
    const ControllerDesign design = make_controller_design(spec, design_file.gains);
    report::ReportData d;
    d.robot = spec.name;
    d.spec_path = UPRIGHT_SEED_SPEC;
    d.spec_sha256 = spec.source_sha256;
    d.tool_version = "upright test";
    d.stages = {{"verify mil", "passed", 0.4, ""}, {"verify pil", "not run", 0, "not part of this test"}};
    d.spec_summary = "seed robot (test)";
    d.gains = report::gain_rows(spec, design_file.gains);
    report::add_loop_analysis(design_file.metrics, nominal_loop_response(spec, design), d);
    const Scenario push = *first_scenario_with(spec, {Excitation::push});
    verify::ReferenceLoopController controller(design);
    verify::MilOptions options;
    options.duration_s = 1.5;
    verify::VerifiedRun run;
    run.run = verify::run_mil(spec, push, controller, options);
    run.checks = verify::check_requirements(run.run.metrics, spec);
    report::add_requirements({run}, "MIL", d);
    report::add_traces({run}, "MIL", d);
    report::add_fixed_point(fixedpoint::analyse(spec, design), nullptr, d);
    d.memory.push_back({"flash", 9000, 30720, "B", "test figure"});
    d.faults.push_back({"all_zeros_at_boot", "registers read zero", "arming refused", true, "fault 3", {}, 0});
    d.traceability_method = "test";
    d.traceability.push_back({"body.mass_kg", {"params.hpp:kAngleKp"}});
    return d;
  }();
  return data;
}

TEST(Report, HasEverySectionAndIsSelfContained) {
  const std::string html = report::render_html(short_report());
  for (const char* id : {"stages", "spec", "gains", "requirements", "trajectories", "fixedpoint", "budgets", "faults",
                         "traceability"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  // The only address is SVG's namespace name, which nothing fetches.
  std::size_t at = 0, addresses = 0;
  while ((at = html.find("http", at)) != std::string::npos) {
    EXPECT_EQ(html.compare(at, 26, "http://www.w3.org/2000/svg"), 0) << html.substr(at, 60);
    ++addresses;
    ++at;
  }
  EXPECT_GE(addresses, 5u);  // Bode magnitude and phase, tilt, wheel speed, step rate
  EXPECT_GE(short_report().bode.size(), 100u);
  EXPECT_TRUE(short_report().margins.has_value());
  EXPECT_LT(html.size(), 400000u);
}

// After a failed tune the report shows what can be met; a tune that passed has no such section.
TEST(Report, ShowsWhatCanBeMetOnlyAfterAFailedTune) {
  EXPECT_EQ(report::render_html(short_report()).find("id=\"achievable\""), std::string::npos);
  report::ReportData d = short_report();
  d.achievable = "requirements.settling_time_s  1.2  1.848  (violated)\nproposed: requirements.settling_time_s = 2 & <more>\n";
  const std::string html = report::render_html(d);
  const std::size_t at = html.find("id=\"achievable\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(at, html.find("id=\"gains\""));
  EXPECT_NE(html.find("requirements.settling_time_s  1.2  1.848  (violated)"), std::string::npos);
  EXPECT_NE(html.find("= 2 &amp; &lt;more&gt;"), std::string::npos);
}

TEST(Report, WritesAtomically) {
  const fs::path dir = scratch("atomic");
  const fs::path path = dir / "report.html";
  std::ofstream(path) << "old";
  report::write_report(path.string(), short_report());
  EXPECT_EQ(read(path), report::render_html(short_report()));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1) << "a temporary file was left behind";
  EXPECT_THROW(report::write_report((dir / "report.html" / "x.html").string(), short_report()), std::runtime_error);
  EXPECT_EQ(read(path), report::render_html(short_report()));
}

struct Pixels {
  int width = 0, height = 0;
  long non_white = 0;
  std::size_t distinct_colours = 0;
};

Pixels decode_png(const fs::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Pixels p;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return p;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) return p;
  p.width = static_cast<int>(image.width);
  p.height = static_cast<int>(image.height);
  std::set<unsigned> colours;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const unsigned c = rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2];
    colours.insert(c);
    if (rgb[i] < 240 || rgb[i + 1] < 240 || rgb[i + 2] < 240) ++p.non_white;
  }
  p.distinct_colours = colours.size();
  return p;
}

TEST(Report, RendersInHeadlessChromiumAsAPageThatIsNotBlank) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs Debian's chromium package)";
  const fs::path dir = scratch("chromium");
  const fs::path page = dir / "report.html", shot = dir / "report.png";
  report::write_report(page.string(), short_report());
  // Root needs --no-sandbox; its own profile folder keeps runs independent.
  const std::string command =
      "HOME=" + dir.string() + " chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--user-data-dir=" + (dir / "profile").string() + " --window-size=1200,1600 --screenshot=" + shot.string() +
      " file://" + page.string() + " >" + (dir / "chromium.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read(dir / "chromium.log");
  const Pixels p = decode_png(shot);
  ASSERT_EQ(p.width, 1200) << read(dir / "chromium.log");
  ASSERT_EQ(p.height, 1600);
  const double inked = static_cast<double>(p.non_white) / (p.width * p.height);
  // Text, tables and the Bode plots cover far more than this; a blank or
  // error page covers less than 1 % with one or two colours.
  EXPECT_GT(inked, 0.05);
  EXPECT_GT(p.distinct_colours, 100u);
  std::printf("screenshot %dx%d: %.1f %% non-white, %zu colours\n", p.width, p.height, 100 * inked,
              p.distinct_colours);
}

}  // namespace
}  // namespace upright::test

namespace upright::test {
namespace {

// `upright all` on bad input: exit 2, the reason named, nothing written.
int run_upright(const std::string& args, const fs::path& log) {
  const int status = std::system((std::string(UPRIGHT_BINARY) + " " + args + " >" + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(UprightAll, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch("all_bad_input");
  const fs::path out = dir / "generated";
  const std::string bad_spec = std::string(UPRIGHT_SOURCE_DIR) + "/tests/spec/bad/a4988_supply.yaml";
  EXPECT_EQ(run_upright("all " + bad_spec + " --generated " + out.string(), dir / "spec.log"), 2);
  EXPECT_NE(read(dir / "spec.log").find("a4988_supply.yaml:"), std::string::npos) << read(dir / "spec.log");
  EXPECT_EQ(run_upright("all " + std::string(UPRIGHT_SEED_SPEC) + " --design " + (dir / "none.yaml").string() +
                            " --generated " + out.string(),
                        dir / "design.log"),
            2);
  EXPECT_NE(read(dir / "design.log").find("stopped at tune"), std::string::npos) << read(dir / "design.log");
  EXPECT_FALSE(fs::exists(out)) << "bad input must leave nothing behind";
}

}  // namespace
}  // namespace upright::test
