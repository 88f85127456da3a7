// Throughput of the shared CSV reader (results/csv_table.h on doe/delimited_text.h): a 10^6-row
// numeric CSV read into its numeric columns, as `vodoe allan`, `ident` and `regress` read their
// input; bytes/s is the file's size over the wall time of CsvTable::Read (file in the page cache).
// The files are written once into $TMPDIR (default /tmp) before the first iteration:
//   csv3 — "t,ex,ey": 10^6 rows of three %.17g numbers (≈ 60 MB), all three columns kept;
//   csv1 — the same file, one column kept (the others split but not parsed);
//   stream — the one column through StreamCsvColumn (`vodoe allan --stream`).
//
//   ./build/release/bench/csv_reader_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <sys/stat.h>

#include <benchmark/benchmark.h>

#include "results/csv_table.h"

namespace {

constexpr int kRows = 1000000;

// Writes the benchmark file once per process; returns its path and sets `bytes`.
const std::string& NumericCsv(std::int64_t& bytes) {
  static std::int64_t size = 0;
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    const std::string p = std::string(tmp != nullptr ? tmp : "/tmp") + "/vodoe_csv_reader_bench.csv";
    std::FILE* f = std::fopen(p.c_str(), "w");
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal;
    std::fputs("t,ex,ey\n", f);
    for (int i = 0; i < kRows; ++i) std::fprintf(f, "%.17g,%.17g,%.17g\n", i / 100.0, 1e-3 * normal(rng), 1e-3 * normal(rng));
    std::fclose(f);
    return p;
  }();
  if (size == 0) {
    struct stat st {};
    ::stat(path.c_str(), &st);
    size = st.st_size;
  }
  bytes = size;
  return path;
}

void BM_ReadNumericCsvThreeColumns(benchmark::State& state) {
  std::int64_t bytes = 0;
  const std::string& path = NumericCsv(bytes);
  for (auto _ : state) {
    const auto t = vodoe::results::CsvTable::Read(path, {.numeric = {"t", "ex", "ey"}, .text = {}});
    benchmark::DoNotOptimize(t.Rows());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.counters["rows"] = kRows;
}
BENCHMARK(BM_ReadNumericCsvThreeColumns)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadNumericCsvOneColumn(benchmark::State& state) {
  std::int64_t bytes = 0;
  const std::string& path = NumericCsv(bytes);
  for (auto _ : state) {
    const auto t = vodoe::results::CsvTable::Read(path, {.numeric = {"ex"}, .text = {}});
    benchmark::DoNotOptimize(t.Numeric("ex").sum());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_ReadNumericCsvOneColumn)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StreamNumericCsvColumn(benchmark::State& state) {
  std::int64_t bytes = 0;
  const std::string& path = NumericCsv(bytes);
  for (auto _ : state) {
    double sum = 0.0;
    vodoe::results::StreamCsvColumn(path, "ex", 65536, [&](const double* v, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) sum += v[i];
    });
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_StreamNumericCsvColumn)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
