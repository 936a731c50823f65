// bin/avfed: the command line, hosting every federate kind for the in-process executive.
#include "avfed/avionics/register.hpp"
#include "avfed/fedkit/launcher.hpp"
#include "avfed/recorder/recorder.hpp"
#include "avfed/replayer/play_commands.hpp"
#include "avfed/replayer/replayer.hpp"
#include "avfed/testfeds/register.hpp"

int main(int argc, char** argv) {
  avfed::fedkit::Registry registry;
  avfed::testfeds::RegisterAll(registry);
  avfed::avionics::RegisterAll(registry);
  avfed::recorder::Register(registry);
  avfed::replayer::Register(registry);
  return avfed::fedkit::AvfedMain(registry, argc, argv, avfed::replayer::PlayCommands());
}
