#pragma once
// Shared by the Vulkan tests: one validated context for the whole binary, and readback helpers.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/vk/context.hpp"
#include "framegraph/vk/gpu_graph.hpp"

namespace fg::test {

/// The context every Vulkan test shares: validation with synchronization checks on. A machine
/// with no Vulkan device fails here, loudly; it never skips.
inline vk::Context& vk_context() {
  static std::unique_ptr<vk::Context> ctx = [] {
    vk::ContextOptions o;
    o.validation = true;
    return std::make_unique<vk::Context>(o);
  }();
  return *ctx;
}

/// The r32f texels of a readback as floats.
inline std::vector<float> floats_of(const vk::Readback& r) {
  std::vector<float> out(r.bytes.size() / sizeof(float));
  std::memcpy(out.data(), r.bytes.data(), out.size() * sizeof(float));
  return out;
}

/// Every validation message seen so far, one per line.
inline std::string validation_text(const vk::Context& ctx) {
  std::string s;
  for (const auto& m : ctx.validation_counts().messages) s += m + "\n";
  return s;
}

/// Runs the built `fg ARGS`, its stdout and stderr into `output` when given; its exit code (-1 when
/// it did not exit). One log per test: ctest runs the tests as parallel processes.
inline int run_fg(const std::string& args, std::string* output = nullptr) {
  const std::string log =
      ::testing::TempDir() + "fg_run_cli_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  const int status = std::system((std::string(FG_BINARY_DIR) + "/fg " + args + " > " + log + " 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    *output = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace fg::test
