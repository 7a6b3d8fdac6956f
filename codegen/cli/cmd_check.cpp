#include <iostream>

#include "commands.hpp"
#include "upright/spec_loader.hpp"
#include "upright/spec_summary.hpp"

namespace upright::cli {

namespace {

struct CheckOptions {
  std::string spec_path;
};

void run_check(const CheckOptions& o) { std::cout << summary_text(load_spec(o.spec_path)); }

}  // namespace

void add_check_command(CLI::App& app) {
  add_spec_command(app, "check", "Validate a robot spec and print its derived figures", run_check);
}

}  // namespace upright::cli
