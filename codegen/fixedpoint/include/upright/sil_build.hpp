// SIL's one way to the generated code: a robot's generated/<robot>/ folder
// compiled for the host with the SIL adapter (codegen/fixedpoint/adapter) into
// a shared object, then loaded. The object is cached under the build folder,
// keyed by the sha256 of the generated sources, the adapter, the interface
// headers and the compile command, so a robot whose generated files did not
// change is compiled once; a new robot needs no rebuild of upright.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "upright/generate.hpp"
#include "upright/sil.hpp"

namespace upright::fixedpoint {

// The generated folder lacks a file, or the compiler rejected it (its output is in what()).
struct SilBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SilBuild {
  std::filesystem::path library;  // the cached shared object
  std::string key_sha256;         // what the cache is keyed by
  bool reused = false;            // found in the cache: nothing was compiled
  double compile_s = 0;           // wall time of the compile (0 when reused)
};

class GeneratedLibrary {
 public:
  // Compiles generated_dir's controller of `robot` (or finds it in the cache)
  // and loads it. Throws SilBuildError.
  static GeneratedLibrary load(const std::filesystem::path& generated_dir, const std::string& robot);
  // The same for a generation held in memory: its files are written to a
  // scratch folder in the cache (the key does not depend on the folder, so
  // the same files in generated/<robot>/ later find this object), compiled,
  // loaded, and the folder removed.
  static GeneratedLibrary load(const std::vector<GeneratedFile>& files, const std::string& robot);

  // A fresh controller of the loaded code, at reset.
  std::unique_ptr<GeneratedController> make() const;
  const SilBuild& build() const { return build_; }

 private:
  using Factory = GeneratedController* (*)();
  GeneratedLibrary(Factory factory, SilBuild build) : factory_(factory), build_(std::move(build)) {}
  Factory factory_;
  SilBuild build_;
};

// The compile command SIL uses for a generated folder (without output path);
// it is part of the cache key.
std::string sil_compile_command(const std::filesystem::path& generated_dir, const std::string& robot);

}  // namespace upright::fixedpoint
