#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "upright/spec_loader.hpp"

namespace {

// "upright tune": which command gave up, for the message.
std::string command_name(const CLI::App& app) {
  const auto commands = app.get_subcommands();
  return commands.empty() ? "upright" : "upright " + commands.front()->get_name();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"upright: model-based design for two-wheeled self-balancing robots on AVR"};
  app.set_version_flag("--version", std::string("upright ") + UPRIGHT_VERSION);
  app.require_subcommand(1);
  upright::cli::add_check_command(app);
  upright::cli::add_tune_command(app);
  upright::cli::add_generate_command(app);
  upright::cli::add_build_command(app);
  upright::cli::add_flash_command(app);
  upright::cli::add_linearize_command(app);
  upright::cli::add_simulate_command(app);
  upright::cli::add_pil_command(app);
  upright::cli::add_verify_command(app);
  upright::cli::add_all_command(app);
  upright::cli::add_blackbox_command(app);
  upright::cli::add_replay_command(app);
  upright::cli::add_campaign_command(app);
  upright::cli::add_monitor_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int status = app.exit(e);
    return status == 0 ? 0 : 2;  // CLI11 uses 0 for --help and --version
  } catch (const upright::SpecError& e) {
    std::fputs(e.what(), stderr);
    return 2;
  } catch (const upright::cli::Exit& e) {
    if (!e.message.empty()) std::cerr << e.message << '\n';
    return e.status;
  } catch (const upright::StepFailure& e) {
    std::cerr << e.what() << '\n';
    return upright::cli::exit_for(e).status;
  } catch (const std::exception& e) {
    // A library gave up (Simbody's integrator, Eigen, Ipopt, the LQR's
    // Riccati iteration) on a spec the loader accepted: a failure of the
    // command, not of the input, and never a signal.
    std::cerr << fmt::format("{}: error: {}\n", command_name(app), e.what());
    return 1;
  } catch (...) {
    std::cerr << fmt::format("{}: error: an exception of unknown type ended the command\n", command_name(app));
    return 1;
  }
  return 0;
}
