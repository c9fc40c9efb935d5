// Replays the saved fuzz inputs in tests/fuzz/regressions/<target>/ (each once a finding of
// tools/run-fuzz.sh, or a hand-written input of the same kind) through the fuzzed entry points:
// every one must load or be rejected with a clean InvalidInput, without crash, sanitizer report,
// other exception or hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "fuzz_inputs.h"

namespace accattack::fuzz {
namespace {

std::vector<std::filesystem::path> Inputs(const std::string& target) {
  const auto dir = std::filesystem::path(ACC_ATTACK_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / target;
  std::vector<std::filesystem::path> out;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().filename() != "README") out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Replay(const std::string& target, void (*run)(const uint8_t*, size_t)) {
  const auto inputs = Inputs(target);
  ASSERT_FALSE(inputs.empty()) << "no saved inputs in tests/fuzz/regressions/" << target;
  for (const auto& p : inputs) {
    SCOPED_TRACE(p.string());
    const std::string data = Read(p);
    const auto start = std::chrono::steady_clock::now();
    EXPECT_NO_THROW(run(reinterpret_cast<const uint8_t*>(data.data()), data.size()));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 5.0) << "an input must not take longer than run-fuzz.sh's -timeout";
  }
}

TEST(FuzzRegression, ExperimentInputs) { Replay("experiment", RunExperimentInput); }
TEST(FuzzRegression, AttackInputs) { Replay("attacks", RunAttacksInput); }
TEST(FuzzRegression, ExpressionInputs) { Replay("expression", RunExpressionInput); }

}  // namespace
}  // namespace accattack::fuzz
