// A recorder process killed with SIGKILL mid-run: the file is readable to its last complete
// chunk, info says it was cut short, and nothing the writer had already written is lost.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/tools.hpp"
#include "avfed/mcap/writer.hpp"
#include "mcap_test_support.hpp"

namespace avfed::mcap {
namespace {

struct Shared {
  std::atomic<std::uint64_t> written{0};  // messages handed to WriteMessage
  std::atomic<std::uint64_t> on_disk{0};  // Writer::messages_on_disk() after the last write
};

[[noreturn]] void RecordForever(const std::filesystem::path& path, Shared* shared, Compression compression,
                                bool background_io) {
  WriterOptions options;
  options.compression = compression;
  options.background_io = background_io;
  options.chunk_size_bytes = 16 * 1024;
  options.chunk_duration_ns = 50'000'000;
  Writer w(path, options);
  const auto schema = w.AddSchema("test::Blob", "omgidl", "module test { struct Blob { octet b; }; };");
  std::uint16_t channels[3];
  for (int c = 0; c < 3; ++c) channels[c] = w.AddChannel(schema, "/crash/" + std::to_string(c), "cdr", {});
  for (std::uint32_t i = 0;; ++i) {
    const auto c = i % 3;
    w.WriteMessage(channels[c], i, std::uint64_t{i} * 1'000'000ull, i, test::Payload(c, i));
    shared->on_disk.store(w.messages_on_disk(), std::memory_order_release);
    shared->written.store(i + 1, std::memory_order_release);
    if (i % 64 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // a paced run
  }
}

class Crash : public ::testing::TestWithParam<std::tuple<Compression, bool>> {};

TEST_P(Crash, KilledRecorderLeavesEveryWrittenChunkReadable) {
  for (int round = 0; round < 3; ++round) {
    const auto path = test::TempPath("crash" + std::to_string(round) + ".mcap");
    void* mem = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(mem, MAP_FAILED);
    auto* shared = new (mem) Shared;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) RecordForever(path, shared, std::get<0>(GetParam()), std::get<1>(GetParam()));
    const std::uint64_t target = 5000 + 3000 * static_cast<std::uint64_t>(round);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (shared->written.load(std::memory_order_acquire) < target && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    const std::uint64_t on_disk = shared->on_disk.load();
    const std::uint64_t written = shared->written.load();
    ::munmap(mem, sizeof(Shared));
    ASSERT_GE(written, target) << "the child did not get far enough";

    const MappedFile file(path);
    std::uint64_t next = 0;
    bool in_order = true, payloads_ok = true;
    const ScanReport r = ScanFile(file.bytes(), [&](const MessageView& m) {
      in_order = in_order && m.sequence == next;
      const auto want = test::Payload(m.sequence % 3, m.sequence);
      payloads_ok = payloads_ok && std::equal(m.data.begin(), m.data.end(), want.begin(), want.end());
      ++next;
    });
    EXPECT_TRUE(r.truncated);
    EXPECT_FALSE(r.footer_seen);
    EXPECT_TRUE(in_order);
    EXPECT_TRUE(payloads_ok);
    EXPECT_GE(r.message_count, on_disk) << "a chunk the writer had written was lost";
    EXPECT_LE(r.message_count, written);
    const InfoReport info = Info(file.bytes());
    EXPECT_TRUE(info.cut_short);
    EXPECT_EQ(info.message_count, r.message_count);
    std::cout << "[ info     ] killed after " << written << " messages (" << on_disk
              << " in written chunks): recovered " << r.message_count << ", file " << file.bytes().size()
              << " bytes, readable to byte " << r.truncated_at << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Recording, Crash,
                         ::testing::Combine(::testing::Values(Compression::kZstd, Compression::kNone),
                                            ::testing::Bool()));

}  // namespace
}  // namespace avfed::mcap
