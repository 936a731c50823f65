// bin/avfed: the command line. Every subcommand's options are its own; usage errors exit 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/fedkit/runner.hpp"
#include "avfed/replayer/play_commands.hpp"
#include "mcap_commands.hpp"
#include "run_command.hpp"
#include "security_command.hpp"

namespace {

constexpr int kExitUsage = 2;

// `avfed schedule S`: the schedule the master would derive, from the cores' own declarations.
// Read-only: cores are constructed, never started, so nothing is opened or written.
int ScheduleCommand(const std::string& file) {
  const avfed::fedkit::Scenario sc = avfed::fedkit::LoadScenario(file);
  avfed::fedkit::LoadPlugins(sc.plugins);
  std::vector<avfed::clock::FederateDecl> decls;
  for (const auto& inst : avfed::fedkit::ConstructFederates(sc, avfed::fedkit::Registry::Global()))
    decls.push_back(inst->Declaration());
  std::printf("%s", avfed::clock::Schedule::Derive(decls, sc.duration).Describe().c_str());
  return 0;
}

// A subcommand that parses its own arguments: argv[0] is `self`, then what CLI11 left.
int Forward(CLI::App& sub, std::string self, int (*main)(int, char**)) {
  std::vector<std::string> rest = sub.remaining();
  std::vector<char*> args = {self.data()};
  for (auto& r : rest) args.push_back(r.data());
  return main(static_cast<int>(args.size()), args.data());
}

int FederateCommand(int argc, char** argv) {
  return avfed::fedkit::FederateMain(avfed::fedkit::Registry::Global(), argc, argv);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"avfed: co-simulation federation of avionics models over DDS, in logical time"};
  app.set_version_flag("--version", "avfed " AVFED_VERSION);
  bool quiet = false;
  std::string log_level = "info";
  app.add_flag("-q,--quiet", quiet, "errors only (same as --log-level error)");
  app.add_option("--log-level", log_level, "messages on stderr from this level up: debug, info, warning, error")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}))
      ->capture_default_str();
  app.require_subcommand(1);
  avfed::cli::RunOptions run;
  avfed::cli::AddRunCommand(app, run);
  avfed::cli::ReplayOptions replay;
  avfed::cli::AddReplayCommand(app, replay);
  std::string schedule_file;
  auto* schedule = app.add_subcommand("schedule", "print the schedule a scenario derives (read-only)");
  schedule->add_option("scenario", schedule_file, "scenario TOML file")->required();
  avfed::cli::SecurityInitOptions security_init;
  auto* security = app.add_subcommand("security", "DDS Security artefacts (docs/security.md)");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init", "make the CAs, an identity per participant, signed governance and per-federate permissions");
  init->add_option("scenario", security_init.scenario, "scenario TOML file")->required();
  init->add_option("-o,--output", security_init.output, "directory to write")->required();
  init->add_option("--days", security_init.days, "validity of certificates and grants")->capture_default_str();
  init->add_flag("--force", security_init.force, "replace the artefacts of an existing directory");
  CLI::App* mcap = nullptr;
  const auto run_mcap = avfed::cli::AddMcapCommands(app, mcap);
  // Subcommands that parse their own arguments (--help too).
  struct Forwarded {
    CLI::App* app;
    std::string self;
    int (*main)(int, char**);
  };
  std::vector<Forwarded> forwarded;
  for (auto [name, description, fn] :
       {std::tuple{"federate", "run one federate of a scenario under the master (what `avfed run` starts per federate)",
                   &FederateCommand},
        std::tuple{"play", "publish a recording on DDS at wall-clock pace, for viewing", &avfed::replayer::PlayMain},
        std::tuple{"echo", "print one topic's samples as CSV lines", &avfed::replayer::EchoMain}}) {
    auto* sub = app.add_subcommand(name, description);
    sub->prefix_command();
    sub->set_help_flag();
    forwarded.push_back({sub, std::string("avfed ") + name, fn});
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  avfed::log::SetLevel(quiet ? avfed::log::Level::kError : avfed::log::ParseLevel(log_level));
  if (run.verbose) avfed::log::SetLevel(avfed::log::Level::kDebug);
  try {
    if (*mcap) return run_mcap();
    // Everything else may meet federate kinds and types: load the installation's plugins first
    // (a scenario's own plugins are loaded with the scenario).
    avfed::fedkit::LoadDefaultPlugins();
    if (app.got_subcommand("run")) return avfed::cli::RunCommand(run);
    if (app.got_subcommand("replay")) return avfed::cli::ReplayCommand(replay);
    if (*schedule) return ScheduleCommand(schedule_file);
    if (*init) return avfed::cli::SecurityInitCommand(security_init);
    for (auto& f : forwarded)
      if (*f.app) return Forward(*f.app, f.self, f.main);
  } catch (const std::exception& e) {
    avfed::log::Error("avfed", e.what());
    return 1;
  }
  return 0;
}
