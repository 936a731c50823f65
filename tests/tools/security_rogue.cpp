// A rogue participant for the security tests: joins a run's domain and partition (with no identity,
// or with the files of one identity), publishes plausible samples on one topic and reads another
// for a while, and reports what it achieved. Exit 0 whatever happened: the test judges the report.
//   security_rogue --vendor cyclone|fastdds --domain N --run-id ID --seconds S
//                  [--security-dir DIR --identity federates/NAME] --write TOPIC --read TOPIC
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/security.hpp"
#include "avfed/fedkit/transport.hpp"
#include "avfed/testfed.hpp"

using namespace avfed;

int main(int argc, char** argv) {
  CLI::App app{"security test rogue participant"};
  fedkit::ParticipantConfig pc;
  std::string run_id, dir, identity, write_topic, read_topic;
  double seconds = 3;
  app.add_option("--vendor", pc.vendor)->required();
  app.add_option("--domain", pc.domain)->required();
  app.add_option("--run-id", run_id)->required();
  app.add_option("--seconds", seconds);
  app.add_option("--security-dir", dir);
  app.add_option("--identity", identity);
  app.add_option("--write", write_topic)->required();
  app.add_option("--read", read_topic)->required();
  CLI11_PARSE(app, argc, argv);
  pc.partition = fedkit::protocol::Partition(run_id);
  pc.name = "rogue";
  if (!dir.empty()) pc.security = fedkit::SecurityFilesOf(dir, identity, pc.vendor);
  std::unique_ptr<fedkit::Transport> transport;
  try {
    transport = fedkit::MakeTransport(pc);
  } catch (const std::exception& e) {
    std::printf("participant refused: %s\n", e.what());
    return 0;
  }
  const auto& ops = OpsOf<msg::test::Scalar>();
  std::unique_ptr<fedkit::Writer> writer;
  std::unique_ptr<fedkit::Reader> reader;
  try {
    writer = transport->CreateWriter(write_topic, ops, fedkit::protocol::Stream());
  } catch (const std::exception& e) {
    std::printf("writer refused: %s\n", e.what());
  }
  try {
    reader = transport->CreateReader(read_topic, ops, fedkit::protocol::Stream(), nullptr);
  } catch (const std::exception& e) {
    std::printf("reader refused: %s\n", e.what());
  }
  long received = 0, written = 0;
  int max_matched_readers = 0, max_matched_writers = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  msg::test::Scalar s{};
  for (std::int64_t k = 0; std::chrono::steady_clock::now() < end; ++k) {
    if (writer) {
      // Plausible: instants of a 8 Hz producer, a value noise could have.
      s.header.instant = k * 125;
      s.header.seq = static_cast<std::uint32_t>(k);
      s.value = 0.01 * static_cast<double>(k % 7);
      writer->Write(&s);
      ++written;
      max_matched_readers = std::max(max_matched_readers, writer->MatchedReaders());
    }
    if (reader) {
      msg::test::Scalar in{};
      while (reader->Take(&in)) ++received;
      max_matched_writers = std::max(max_matched_writers, reader->MatchedWriters());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("written %ld matched_readers %d received %ld matched_writers %d\n", written, max_matched_readers,
              received, max_matched_writers);
  return 0;
}
