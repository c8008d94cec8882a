#pragma once
// The GPUs the cost model knows: each a family Mesa's RADV driver compiles for without the
// hardware (RADV_FORCE_FAMILY), with the published figures the model's roofline takes. No
// Vulkan here: the numbers are data.

#include <string>
#include <string_view>
#include <vector>

namespace fg::cost {

/// One GPU as the model sees it.
struct GpuModel {
  std::string id;            ///< what --gpu takes: the RADV family name (navi21)
  std::string product;       ///< AMD Radeon RX 6900 XT
  std::string architecture;  ///< RDNA 2
  int compute_units = 0;
  int simds_per_cu = 0;      ///< SIMD32 x 2 on RDNA, SIMD16 x 4 on GCN
  double clock_mhz = 0;      ///< the published boost ("up to") clock
  double bandwidth_gbs = 0;  ///< DRAM bandwidth, GB/s (10^9 bytes)
  int rops = 0;              ///< colour pixels written per clock
  std::string source;        ///< where the figures come from
  int simds() const { return compute_units * simds_per_cu; }
};

/// Every model, the default (navi21) first.
const std::vector<GpuModel>& gpu_models();
/// The model `id` names (case-insensitive); nullptr when none does.
const GpuModel* find_gpu_model(std::string_view id);
/// "navi21, navi10, ..." for messages.
std::string gpu_model_ids();

}  // namespace fg::cost
