// `avfed mcap info|check|recover|export|report`: inspect, validate, repair and export recordings.
// Exit status 0, 3 when the file is usable but was cut short (data lost), 1 when it is damaged.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace avfed::cli {

// Adds the `mcap` group to `app`; returns the function that runs whichever subcommand was chosen
// (call it only when the group was parsed).
std::function<int()> AddMcapCommands(CLI::App& app, CLI::App*& group);

}  // namespace avfed::cli
