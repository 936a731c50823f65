// MCAP writer throughput (samples/s and MB/s of payload), with and without zstd, and the linear
// scan rate of the reader. Target: >= 200 k samples/s.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <vector>

#include "avfed/mcap/reader.hpp"
#include "avfed/mcap/writer.hpp"

namespace {

std::filesystem::path BenchFile(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string("avfed_mcap_bench_") + std::to_string(::getpid()) + "_" + name);
}

// Payloads shaped like avionics samples: a Stamp header then slowly varying doubles.
std::vector<std::vector<std::uint8_t>> Payloads(std::size_t size, int channels) {
  std::vector<std::vector<std::uint8_t>> out(channels, std::vector<std::uint8_t>(size, 0));
  for (int c = 0; c < channels; ++c) {
    out[c][1] = 0x01;
    for (std::size_t i = 24; i + 8 <= size; i += 8) {
      const double v = 1000.0 * c + 0.001 * static_cast<double>(i);
      std::memcpy(&out[c][i], &v, 8);
    }
  }
  return out;
}

void BM_WriteMessages(benchmark::State& state) {
  const auto compression = state.range(0) ? avfed::mcap::Compression::kZstd : avfed::mcap::Compression::kNone;
  const auto payload_size = static_cast<std::size_t>(state.range(1));
  constexpr int kChannels = 16;
  auto payloads = Payloads(payload_size, kChannels);
  const auto path = BenchFile("write.mcap");
  avfed::mcap::WriterOptions options;
  options.compression = compression;
  options.zstd_level = static_cast<int>(state.range(2));
  options.background_io = state.range(3) != 0;
  std::uint64_t uncompressed = 0, stored = 0;
  {
    avfed::mcap::Writer w(path, options);
    std::vector<std::uint16_t> ids;
    const auto schema = w.AddSchema("bench::Sample", "omgidl", "module bench { struct Sample { octet b; }; };");
    for (int c = 0; c < kChannels; ++c) ids.push_back(w.AddChannel(schema, "bench/" + std::to_string(c), "cdr", {}));
    std::uint64_t i = 0;
    std::uint64_t noise = 0x9E3779B97F4A7C15ull;
    for (auto _ : state) {
      const int c = static_cast<int>(i % kChannels);
      auto& p = payloads[c];
      std::memcpy(&p[4], &i, 8);  // instant: every sample differs
      // Sensor-like doubles: a slow trend plus noise in the low mantissa bits, fresh every sample
      // (so the compression ratio is not the flattering one of constant payloads).
      for (std::size_t k = 24; k + 8 <= payload_size; k += 8) {
        noise = noise * 6364136223846793005ull + 1442695040888963407ull;
        const double v = 1000.0 * c + 0.01 * static_cast<double>(i) + static_cast<double>(k) +
                         static_cast<double>(noise >> 44) * 1e-9;
        std::memcpy(&p[k], &v, 8);
      }
      w.WriteMessage(ids[c], static_cast<std::uint32_t>(i / kChannels), i * 1'000'000ull, i, p);
      ++i;
    }
    const auto totals = w.Close();
    uncompressed = totals.uncompressed_chunk_bytes;
    stored = totals.compressed_chunk_bytes;
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(payload_size));
  state.counters["compression_ratio"] = stored ? static_cast<double>(uncompressed) / static_cast<double>(stored) : 0.0;
}
// Args: zstd?, payload bytes, zstd level, background I/O thread?
BENCHMARK(BM_WriteMessages)
    ->ArgNames({"zstd", "bytes", "level", "bg"})
    ->Args({0, 28, 0, 0})
    ->Args({1, 28, 1, 0})
    ->Args({1, 28, 3, 0})
    ->Args({0, 200, 0, 0})
    ->Args({1, 200, 1, 0})
    ->Args({1, 200, 3, 0})
    ->Args({1, 200, 1, 1})
    ->Args({0, 1000, 0, 0})
    ->Args({1, 1000, 1, 0})
    ->Args({1, 1000, 1, 1})
    ->MinTime(0.5)
    ->UseRealTime();

void BM_ScanMessages(benchmark::State& state) {
  const auto path = BenchFile("scan.mcap");
  avfed::mcap::WriterOptions options;
  options.compression = state.range(0) ? avfed::mcap::Compression::kZstd : avfed::mcap::Compression::kNone;
  auto payloads = Payloads(200, 16);
  constexpr std::uint64_t kMessages = 200'000;
  {
    avfed::mcap::Writer w(path, options);
    std::vector<std::uint16_t> ids;
    for (int c = 0; c < 16; ++c) ids.push_back(w.AddChannel(0, "bench/" + std::to_string(c), "cdr", {}));
    for (std::uint64_t i = 0; i < kMessages; ++i) {
      std::memcpy(&payloads[i % 16][4], &i, 8);
      w.WriteMessage(ids[i % 16], 0, i * 1'000'000ull, i, payloads[i % 16]);
    }
  }
  const avfed::mcap::MappedFile file(path);
  for (auto _ : state) {
    std::uint64_t n = 0;
    avfed::mcap::ScanFile(file.bytes(), [&](const avfed::mcap::MessageView& m) { n += m.data.size(); });
    benchmark::DoNotOptimize(n);
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kMessages));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(kMessages * 200));
}
BENCHMARK(BM_ScanMessages)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
