// What `avfed play` publishes: the selected channels of a recording, their samples decoded into
// the live IDL's plain structs, grouped into instants (one log time each) within [start, end].
// Reads with mcap::ScanFile, so a file cut short plays to its last complete chunk. No DDS.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/replayer/playback.hpp"
#include "avfed/type_ops.hpp"

namespace avfed::replayer {

class PlayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlanOptions {
  std::vector<std::string> topics{"*"};  // fnmatch patterns, as the recorder's include list
  std::optional<double> start_s;         // logical seconds (log_time); default: the file's first message
  std::optional<double> end_s;           // default: the file's last message
};

struct PlayTopic {
  std::string topic;
  const TypeOps* type = nullptr;
  std::uint64_t samples = 0;  // within [start, end]
};

struct PlaySample {
  std::uint64_t log_time_ns = 0;
  std::size_t topic = 0;            // index into PlayPlan::topics
  std::vector<std::uint8_t> plain;  // the decoded struct, type->size bytes
};

struct PlayPlan {
  std::vector<PlayTopic> topics;
  std::vector<PlaySample> samples;     // by log time, ties in file order
  std::vector<InstantRange> instants;  // ranges of `samples`
  std::uint64_t file_start_ns = 0;     // the file's message time range (all channels)
  std::uint64_t file_end_ns = 0;
  std::uint64_t start_ns = 0;  // the selected range
  std::uint64_t end_ns = 0;
  bool cut_short = false;
  std::string cut_short_reason;
  std::vector<std::string> warnings;  // e.g. a topic pattern that matches nothing
  std::vector<std::uint64_t> InstantTimes() const;
};

// Throws PlayError naming the file and the option for: not MCAP / damaged, no channel selected,
// a channel without avfed type metadata or of a type this build lacks, a type-hash mismatch
// (mcap::RequireChannelType's message: type name and both hashes), --start/--end outside the
// file's time range or not start < end, nothing recorded in [start, end].
PlayPlan LoadPlayPlan(const std::filesystem::path& file, const PlanOptions& options);

}  // namespace avfed::replayer
