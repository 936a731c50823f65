#include "avfed/fedkit/plugins.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>

#include "avfed/fedkit/scenario.hpp"

// Set by CMake: where the plugin directory and the data directory lie relative to the library
// directory (the same in the build tree and in an installation).
#ifndef AVFED_PLUGIN_SUBDIR
#define AVFED_PLUGIN_SUBDIR "avfed/plugins"
#endif
#ifndef AVFED_DATA_FROM_LIBDIR
#define AVFED_DATA_FROM_LIBDIR "../share/avfed"
#endif

namespace avfed::fedkit {

namespace fs = std::filesystem;

namespace {

std::mutex g_mu;
std::vector<std::string> g_loaded;  // canonical paths, load order
bool g_defaults_loaded = false;

void LoadOne(const fs::path& file) {
  std::error_code ec;
  const fs::path canonical = fs::canonical(file, ec);
  if (ec) throw ScenarioError("federate plugin " + file.string() + ": no such file");
  if (std::find(g_loaded.begin(), g_loaded.end(), canonical.string()) != g_loaded.end()) return;
  // RTLD_NOW: an unresolved symbol is reported here, naming the plugin, not at its first call.
  if (!dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    const char* why = dlerror();
    throw ScenarioError("federate plugin " + canonical.string() + ": cannot load: " + (why ? why : "unknown error"));
  }
  g_loaded.push_back(canonical.string());
}

void LoadDirectory(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path());
  std::sort(files.begin(), files.end());  // a fixed order: registration order is reproducible
  for (const auto& f : files) LoadOne(f);
}

}  // namespace

fs::path LibraryDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&LibraryDir), &info) && info.dli_fname)
    return fs::weakly_canonical(fs::path(info.dli_fname)).parent_path();
  return fs::current_path();
}

fs::path DataDir() { return (LibraryDir() / AVFED_DATA_FROM_LIBDIR).lexically_normal(); }

std::string DataFile(const std::string& relative) {
  const fs::path p = DataDir() / relative;
  if (!fs::exists(p))
    throw ScenarioError("data file " + p.string() + " not found (is avfed installed whole? data directory " +
                        DataDir().string() + ")");
  return p.string();
}

void LoadDefaultPlugins() {
  std::lock_guard l(g_mu);
  if (g_defaults_loaded) return;
  g_defaults_loaded = true;
  LoadDirectory(LibraryDir() / AVFED_PLUGIN_SUBDIR);
  if (const char* env = std::getenv("AVFED_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string entry;
    while (std::getline(ss, entry, ':')) {
      if (entry.empty()) continue;
      if (fs::is_directory(entry))
        LoadDirectory(entry);
      else
        LoadOne(entry);
    }
  }
}

void LoadPlugins(const std::vector<std::string>& files) {
  std::lock_guard l(g_mu);
  for (const auto& f : files) LoadOne(f);
}

std::vector<std::string> LoadedPlugins() {
  std::lock_guard l(g_mu);
  return g_loaded;
}

}  // namespace avfed::fedkit
