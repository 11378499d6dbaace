// `make bench` runs every program its loop lists with --benchmark_out: a program in that list
// that is not a Google Benchmark program (movingai_bench, a tool with its own usage) makes the
// command exit 1. The loop lists the sources bench/*_bench.cpp, which CMake builds only with
// -DBUILD_BENCHMARKS=ON; each must be a Google Benchmark program, and none may be a tool.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(BenchLoop, MakefileAndCMakeListTheSameSources) {
  const fs::path root(EE_SOURCE_DIR);
  const std::string makefile = ReadFile(root / "Makefile");
  const std::string cmake = ReadFile(root / "CMakeLists.txt");
  ASSERT_FALSE(makefile.empty());
  EXPECT_NE(makefile.find("for src in $(ROOT)/bench/*_bench.cpp"), std::string::npos)
      << "the bench loop must list bench/*_bench.cpp sources, not every *_bench program";
  EXPECT_NE(cmake.find("file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)"),
            std::string::npos);
}

TEST(BenchLoop, EveryListedSourceIsAGoogleBenchmarkProgram) {
  const fs::path bench = fs::path(EE_SOURCE_DIR) / "bench";
  int programs = 0;
  for (const auto& entry : fs::directory_iterator(bench)) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_bench.cpp";
    if (name.size() < suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(),
                                                    suffix) != 0) {
      continue;
    }
    ++programs;
    // BENCHMARK_MAIN(), or an own main that hands the flags to benchmark::Initialize (which
    // then accepts --benchmark_out).
    const std::string text = ReadFile(entry.path());
    EXPECT_TRUE(text.find("BENCHMARK_MAIN()") != std::string::npos ||
                text.find("benchmark::Initialize(&argc, argv)") != std::string::npos)
        << name << " is in make bench's loop but is not a Google Benchmark program";
  }
  EXPECT_GE(programs, 1);
  EXPECT_FALSE(fs::exists(bench / "movingai_bench.cpp"))
      << "movingai_bench is a tool (src/tools/), not a benchmark program";
}

}  // namespace
