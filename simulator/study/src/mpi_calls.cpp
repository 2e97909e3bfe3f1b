// Loading the study's MPI plugin (mpi_calls.hpp).
#include "mpi_calls.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace liqcrit::study::detail {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPluginName = "liqcrit_study_mpi.so";

std::vector<fs::path> candidates() {
  std::vector<fs::path> places;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    places.push_back(exe.parent_path() / kPluginName);
    places.push_back(exe.parent_path() / ".." / "lib" / "liqcrit" / kPluginName);
  }
#ifdef LIQCRIT_MPI_PLUGIN_DIR
  places.push_back(fs::path(LIQCRIT_MPI_PLUGIN_DIR) / kPluginName);
#endif
  return places;
}

const LiqcritMpiCalls& load() {
  std::string tried;
  for (const fs::path& p : candidates()) {
    std::error_code ec;
    if (!fs::exists(p, ec)) {
      tried += (tried.empty() ? "" : ", ") + p.string();
      continue;
    }
    // RTLD_GLOBAL: MPI implementations load their own components, which look up its symbols.
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      throw std::runtime_error("cannot load the MPI plugin " + p.string() + ": " +
                               (why ? why : "unknown error"));
    }
    const auto entry = reinterpret_cast<LiqcritMpiEntry>(dlsym(handle, "liqcrit_study_mpi"));
    const LiqcritMpiCalls* calls = entry ? entry(kLiqcritMpiAbi) : nullptr;
    if (calls == nullptr)
      throw std::runtime_error("the MPI plugin " + p.string() +
                               " is of another liqcrit version (rebuild or reinstall liqcrit)");
    return *calls;
  }
  throw std::runtime_error("launched under MPI, but the MPI plugin " + std::string(kPluginName) +
                           " is not installed (looked for " + tried + ")");
}

}  // namespace

const LiqcritMpiCalls& mpiCalls() {
  static const LiqcritMpiCalls& calls = load();
  return calls;
}

}  // namespace liqcrit::study::detail
