#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace upright::test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace upright::test
