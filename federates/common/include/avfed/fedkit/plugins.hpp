// Federate plugins and the installation's own directories.
//
// A plugin is a shared module (built with the CMake function avfed_add_federate) whose cores
// register their kinds with AVFED_REGISTER_FEDERATE and whose IDL types register themselves when
// it is loaded. A process that runs a scenario loads, once each:
//   1. every *.so in the installation's plugin directory (<libdir>/avfed/plugins), in name order;
//   2. each entry of the AVFED_PLUGIN_PATH environment variable (':'-separated files or directories);
//   3. the scenario's `[run] plugins` (files, relative to the scenario file).
// Directories are found relative to libavfed_fedkit.so, so an installed tree can be moved.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace avfed::fedkit {

// 1 and 2 above. Idempotent; an unloadable plugin is an error naming the file and the reason.
void LoadDefaultPlugins();
// Loads these plugin files (absolute paths, or relative to the working directory).
void LoadPlugins(const std::vector<std::string>& files);
// Every plugin file loaded so far, in load order.
std::vector<std::string> LoadedPlugins();

// <prefix>/<libdir>: the directory that holds libavfed_fedkit.so.
std::filesystem::path LibraryDir();
// <prefix>/share/avfed: data files (models' parameter files and tables, scenarios, IDL).
std::filesystem::path DataDir();
// A file under DataDir(), checked to exist (the error names the path and the installation).
std::string DataFile(const std::string& relative);

}  // namespace avfed::fedkit
