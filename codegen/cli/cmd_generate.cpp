// upright generate SPEC [--design FILE] [--out DIR] [--check]
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "pipeline.hpp"
#include "project_paths.hpp"
#include "upright/generate_from_design.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

namespace fs = std::filesystem;

struct GenerateOptions {
  std::string spec_path, design_path, out_dir, templates_dir = UPRIGHT_TEMPLATES_DIR;
  bool check = false;
};

}  // namespace

fixedpoint::Generation generate_or_exit(const RobotSpec& spec, const std::string& design_path,
                                        const std::string& templates_dir) {
  try {
    return fixedpoint::generate_from_design(spec, design_path, templates_dir, UPRIGHT_VERSION);
  } catch (const fixedpoint::FixedPointError& e) {
    throw Exit{1, std::string("upright generate: ") + spec.name + ": " + e.what()};
  } catch (const SpecError&) {
    throw;  // the design file's diagnostics, status 2
  } catch (const std::runtime_error& e) {
    throw Exit{2, std::string("upright generate: ") + e.what()};
  }
}

namespace {

void run_generate(const GenerateOptions& o) {
  const RobotSpec spec = load_spec(o.spec_path);
  const std::string out_dir = o.out_dir.empty() ? project_paths(o.spec_path).generated_dir(spec.name).string() : o.out_dir;
  const std::string design_path = o.design_path.empty() ? (fs::path(out_dir) / "design.yaml").string() : o.design_path;
  if (!fs::exists(design_path))
    throw Exit{2, design_path + ": no design file; run `upright tune " + o.spec_path + "` first or pass --design"};
  const fixedpoint::Generation g = generate_or_exit(spec, design_path, o.templates_dir);
  if (o.check) {
    const std::vector<std::string> stale = fixedpoint::stale_files(out_dir, g.files);
    if (stale.empty()) {
      std::cout << out_dir << ": up to date\n";
      return;
    }
    std::string msg = "stale generated files (run `upright generate " + o.spec_path + "`):";
    for (const auto& f : stale) msg += "\n  " + f;
    throw Exit{1, msg};
  }
  fixedpoint::write_generated(out_dir, g.files);
  std::cout << "wrote " << out_dir << " (" << g.files.size() << " files)\n";
  for (const auto& b : g.plan.budgets)
    std::cout << "  " << b.signal << ": error bound " << b.bound << " " << b.si_unit << " (budget " << b.budget << ")\n";
}

}  // namespace

void add_generate_command(CLI::App& app) {
  const auto [cmd, o] =
      add_spec_command(app, "generate", "Generate the fixed-point controller into generated/<robot>/", run_generate);
  cmd->add_option("--design", o->design_path, "design file (default generated/<robot>/design.yaml)");
  cmd->add_option("--out", o->out_dir, "output folder (default generated/<robot>/ beside models/)");
  add_templates_dir_option(*cmd, o->templates_dir);
  cmd->add_flag("--check", o->check, "exit 1 naming the files that differ from a fresh generation");
}

}  // namespace upright::cli
