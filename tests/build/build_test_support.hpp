// Running the upright command from tests and reading numbers off its report.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <regex>
#include <string>

namespace upright::test {

struct CommandRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

inline CommandRun run(const std::string& command) {
  CommandRun r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string build_dir(const std::string& robot) { return std::string(UPRIGHT_TEST_BUILD_DIR) + "/" + robot; }

inline CommandRun build(const std::string& robot) {
  return run(std::string(UPRIGHT_EXE) + " build " + UPRIGHT_MODELS_DIR + "/" + robot + ".yaml --build-dir " +
             build_dir(robot));
}

// The bytes on a report line "  <name>  <used> B of <limit> B ...", -1 when absent.
inline long reported_bytes(const std::string& report, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(report, m, std::regex("\\n  " + name + "\\s+(\\d+) B of\\s+(\\d+) B"))) return -1;
  return std::stol(m[1]);
}

}  // namespace upright::test
