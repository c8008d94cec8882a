#include "framegraph/cost/gpu_model.hpp"

#include <algorithm>
#include <cctype>

namespace fg::cost {

const std::vector<GpuModel>& gpu_models() {
  // Compute units, boost clock, memory bus and speed (bandwidth = bus bits / 8 x Gbps) and ROPs
  // as AMD publishes them for each product; SIMDs per CU from the architecture's whitepaper.
  static const std::vector<GpuModel> models = {
      {"navi21", "AMD Radeon RX 6900 XT", "RDNA 2", 80, 2, 2250, 512.0, 128,
       "AMD product specifications: 80 CUs, boost up to 2250 MHz, 16 Gbps GDDR6 on 256 bits, 128 ROPs"},
      {"navi10", "AMD Radeon RX 5700 XT", "RDNA", 40, 2, 1905, 448.0, 64,
       "AMD product specifications: 40 CUs, boost up to 1905 MHz, 14 Gbps GDDR6 on 256 bits, 64 ROPs"},
      {"navi23", "AMD Radeon RX 6600 XT", "RDNA 2", 32, 2, 2589, 256.0, 64,
       "AMD product specifications: 32 CUs, boost up to 2589 MHz, 16 Gbps GDDR6 on 128 bits, 64 ROPs"},
      {"gfx1100", "AMD Radeon RX 7900 XTX", "RDNA 3", 96, 2, 2500, 960.0, 192,
       "AMD product specifications: 96 CUs, boost up to 2500 MHz, 20 Gbps GDDR6 on 384 bits, 192 ROPs"},
      {"vega10", "AMD Radeon RX Vega 64", "GCN 5", 64, 4, 1546, 483.8, 64,
       "AMD product specifications: 64 CUs, boost 1546 MHz, HBM2 at 1.89 Gbps on 2048 bits, 64 ROPs"},
      {"polaris10", "AMD Radeon RX 480", "GCN 4", 36, 4, 1266, 256.0, 32,
       "AMD product specifications: 36 CUs, boost 1266 MHz, 8 Gbps GDDR5 on 256 bits, 32 ROPs"},
  };
  return models;
}

const GpuModel* find_gpu_model(std::string_view id) {
  auto lower = [](std::string_view s) {
    std::string o(s);
    std::transform(o.begin(), o.end(), o.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return o;
  };
  const std::string want = lower(id);
  for (const auto& m : gpu_models())
    if (m.id == want) return &m;
  return nullptr;
}

std::string gpu_model_ids() {
  std::string s;
  for (const auto& m : gpu_models()) s += (s.empty() ? "" : ", ") + m.id;
  return s;
}

}  // namespace fg::cost
