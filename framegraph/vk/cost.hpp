#pragma once
// A captured frame (cost_capture.hpp) costed on a GPU that is not here: every program it ran is
// compiled by that GPU's compiler on a compiler-only device (null_device.hpp), and every
// dispatch and draw is put through the cost model (framegraph/cost/model.hpp) with its waves,
// its bytes and its loops' measured trips. Deterministic: the same frame gives the same numbers.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/format.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/cost/model.hpp"
#include "framegraph/vk/cost_capture.hpp"
#include "framegraph/vk/null_device.hpp"

namespace fg::vk {

/// One dispatch or draw, costed.
struct DispatchCost {
  std::string shader;
  std::uint32_t groups[3] = {0, 0, 0};  ///< workgroups; draws: 0
  cost::Work work;
  cost::WorkCost model;
};

/// One pass, costed: the sum of its dispatches and draws.
struct PassCost {
  std::string name, type;
  bool modelled = false;
  std::string note;  ///< why it is not modelled, or what was assumed
  std::vector<DispatchCost> dispatches;
  double waves = 0;
  double bytes_read = 0, bytes_written = 0;
  double alu_ms = 0, memory_ms = 0, export_ms = 0, ms = 0;
  double copy_ratio = 0;  ///< ms over the frame's copy (FrameCost::copy_ms)
};

struct FrameCost {
  std::string gpu;     ///< the model's id
  std::string device;  ///< the compiler-only device's name
  Extent2D size{};
  std::vector<PassCost> passes;
  double ms = 0;  ///< the passes' sum
  /// The same-bytes copy: the backend's copy shader moving one rgba16f image of `size`.
  double copy_ms = 0;
  std::vector<std::string> notes;
};

/// Compiles and costs frames for one GPU model; compiles each program once.
class CostModeller {
 public:
  /// Throws vk::Error when the compiler-only device cannot be made (NullDevice).
  explicit CostModeller(const cost::GpuModel& gpu);
  const cost::GpuModel& gpu() const { return gpu_; }
  const std::string& device_name() const { return device_.device_name(); }

  /// `frame` costed; `size` is the graph's output size (the copy's).
  FrameCost model(const CapturedFrame& frame, Extent2D size);

  /// One compute program's statistics and the weights of its marked loops (trips not set).
  struct Compiled {
    cost::ShaderStats stats;
    std::vector<cost::LoopWeight> loops;
    std::string note;  ///< what could not be weighed
  };
  const Compiled& compile(const CapturedProgram& program);

 private:
  double probe_latency();  // the probe's latency outside any loop (cost_probe.comp)

  cost::GpuModel gpu_;
  NullDevice device_;
  std::map<std::string, Compiled> compiled_;
  std::map<std::string, std::vector<cost::ShaderStats>> drawn_;
  double probe_ = -1;
  double copy_ms_ = -1;
  Extent2D copy_size_{};
};

}  // namespace fg::vk
