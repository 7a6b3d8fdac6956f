// upright blackbox --port DEV --out FILE.csv [--spec SPEC] [--save-image FILE]
// upright blackbox --image FILE --out FILE.csv [--spec SPEC]
//
// Downloads the robot's blackbox (the last 0.5 s before its last fault or
// fall, kept in EEPROM) over MSP 70/71 and writes it as CSV in SI units,
// converted with the spec's IMU scales (default: the seed robot's). Exit 1
// when no record is stored or it is from another spec's firmware, 2 for bad
// input: a port that cannot be opened or does not answer, a record cut
// short or corrupt (the byte offset named); nothing is written then.
#include <iostream>

#include "commands.hpp"
#include "upright/blackbox_download.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

struct BlackboxOptions {
  std::string port, image_in, image_out, csv_out, spec_path;
  double timeout_s = 1.0;
};

void run_blackbox(const BlackboxOptions& o) {
  groundstation::BlackboxCommand c;
  c.port = o.port;
  c.image_in = o.image_in;
  c.image_out = o.image_out;
  c.csv_out = o.csv_out;
  c.reply_timeout_s = o.timeout_s;
  c.config_id_check = o.spec_path.empty() ? groundstation::ConfigIdCheck::none
                                          : groundstation::ConfigIdCheck::against_spec;
  c.spec = load_spec(o.spec_path.empty() ? UPRIGHT_SOURCE_DIR "/models/seed-robot.yaml" : o.spec_path);
  groundstation::run_blackbox_command(c, std::cout);
}

}  // namespace

void add_blackbox_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("blackbox", "Download the robot's blackbox (the record of its last fault) as CSV");
  auto o = std::make_shared<BlackboxOptions>();
  CLI::Option* port = cmd->add_option("--port", o->port, "the robot's serial port (e.g. /dev/rfcomm0, a PIL pty)");
  CLI::Option* image = cmd->add_option("--image", o->image_in, "a saved blackbox area image instead of a robot");
  port->excludes(image);
  cmd->add_option("--out", o->csv_out, "the CSV to write")->required();
  cmd->add_option("--spec", o->spec_path, "the robot's spec: IMU scales, baud, config id (default: the seed robot)");
  cmd->add_option("--save-image", o->image_out, "also keep the downloaded area's bytes");
  cmd->add_option("--timeout-s", o->timeout_s, "seconds to wait for each reply")->check(CLI::PositiveNumber);
  cmd->callback([o, port, image] {
    if (port->count() == 0 && image->count() == 0) throw Exit{2, "upright blackbox: give --port DEV or --image FILE"};
    run_blackbox(*o);
  });
}

}  // namespace upright::cli
