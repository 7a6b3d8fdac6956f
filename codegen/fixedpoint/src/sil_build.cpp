#include "upright/sil_build.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <vector>

#include "upright/file_io.hpp"
#include "upright/generate.hpp"
#include "upright/run_command.hpp"
#include "upright/sha256.hpp"

namespace upright::fixedpoint {

namespace {

namespace fs = std::filesystem;

// The adapter's entry point (adapter/generated_adapter.cpp).
constexpr const char* kFactorySymbol = "upright_sil_make_controller";

// The folders whose headers the adapter includes: a change in any of them may
// change the interface the loaded object is called through.
const std::vector<fs::path>& interface_include_dirs() {
  static const std::vector<fs::path> dirs = {UPRIGHT_SIL_INCLUDE_DIRS};
  return dirs;
}

std::vector<fs::path> sorted_sources(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".cpp" || ext == ".hpp" || ext == ".inc")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The folder's own path is not part of the key: every file the compile
// reads from it is, so the same content in another folder is the same object.
// So are the static sources every controller is compiled with.
std::string cache_key(const fs::path& generated_dir, const std::string& robot) {
  std::string material = sil_compile_command("GENERATED", robot) + '\n' + read_file(UPRIGHT_SIL_ADAPTER);
  for (const fs::path& f : sorted_sources(generated_dir)) material += f.filename().string() + '\n' + read_file(f);
  for (const fs::path& f : sorted_sources(static_dir(UPRIGHT_TEMPLATES_DIR)))
    material += f.filename().string() + '\n' + read_file(f);
  for (const fs::path& dir : interface_include_dirs())
    for (const fs::path& f : sorted_sources(dir / "upright")) material += f.filename().string() + '\n' + read_file(f);
  return sha256_hex(material);
}

// Compiles to a file of this process's own, then renames it into place, so
// two processes building the same key never see each other's half-written object.
double compile_into(const fs::path& library, const std::string& command) {
  fs::create_directories(library.parent_path());
  const fs::path partial = library.string() + fmt::format(".partial.{}", getpid());
  const auto start = std::chrono::steady_clock::now();
  const CommandResult r = run_captured(command + " -o " + shell_quote(partial.string()));
  if (r.status != 0) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw SilBuildError(fmt::format("SIL: the host compiler rejected the generated code (exit {}):\n{}\n{}", r.status,
                                    command, r.output));
  }
  fs::rename(partial, library);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Loaded objects stay loaded for the process: controllers made from them may
// outlive every GeneratedLibrary.
void* open_once(const fs::path& library) {
  static std::mutex mutex;
  static std::map<std::string, void*> handles;
  std::lock_guard<std::mutex> lock(mutex);
  void*& handle = handles[library.string()];
  if (!handle) handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw SilBuildError(fmt::format("SIL: cannot load {}: {}", library.string(), dlerror()));
  return handle;
}

}  // namespace

std::string sil_compile_command(const fs::path& generated_dir, const std::string& robot) {
  std::string command = fmt::format("{} {} -fPIC -shared", shell_quote(UPRIGHT_SIL_CXX), UPRIGHT_SIL_CXX_FLAGS);
  command += " -I" + shell_quote(generated_dir.string());
  command += " -I" + shell_quote(static_dir(UPRIGHT_TEMPLATES_DIR).string());
  for (const fs::path& dir : interface_include_dirs()) command += " -I" + shell_quote(dir.string());
  command += fmt::format(" -DUPRIGHT_GENERATED_NAMESPACE={} -DUPRIGHT_GENERATED_ROBOT={}", robot_identifier(robot),
                         shell_quote("\"" + robot + "\""));
  command += " " + shell_quote((generated_dir / "controller.cpp").string()) + " " +
             shell_quote(static_source(UPRIGHT_TEMPLATES_DIR).string()) + " " + shell_quote(UPRIGHT_SIL_ADAPTER);
  return command;
}

GeneratedLibrary GeneratedLibrary::load(const fs::path& generated_dir, const std::string& robot) {
  for (const char* name : {"controller.cpp", "controller.hpp"})
    if (!fs::is_regular_file(generated_dir / name))
      throw SilBuildError(fmt::format("SIL: {} has no {} (run `upright generate`)", generated_dir.string(), name));
  const fs::path dir = fs::absolute(generated_dir).lexically_normal();
  const std::string command = sil_compile_command(dir, robot);
  SilBuild build;
  build.key_sha256 = cache_key(dir, robot);
  build.library = fs::path(UPRIGHT_SIL_CACHE_DIR) / fmt::format("{}-{}.so", robot, build.key_sha256.substr(0, 16));
  build.reused = fs::is_regular_file(build.library);
  if (!build.reused) build.compile_s = compile_into(build.library, command);
  void* symbol = dlsym(open_once(build.library), kFactorySymbol);
  if (!symbol) throw SilBuildError(fmt::format("SIL: {} has no {}", build.library.string(), kFactorySymbol));
  return GeneratedLibrary(reinterpret_cast<Factory>(symbol), std::move(build));
}

GeneratedLibrary GeneratedLibrary::load(const std::vector<GeneratedFile>& files, const std::string& robot) {
  const fs::path scratch = fs::path(UPRIGHT_SIL_CACHE_DIR) / fmt::format("scratch-{}-{}", robot, getpid());
  fs::remove_all(scratch);
  write_generated(scratch.string(), files);
  struct RemoveOnExit {
    fs::path dir;
    ~RemoveOnExit() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } remove{scratch};
  return load(scratch, robot);
}

std::unique_ptr<GeneratedController> GeneratedLibrary::make() const {
  return std::unique_ptr<GeneratedController>(factory_());
}

}  // namespace upright::fixedpoint
