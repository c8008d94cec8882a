#pragma once
// A bench session's camera path and what it keeps of it between measurements: the scene runtime
// the passes draw with, the pixels the output is scored over, the mirror's mask, and the crop
// window chosen on the first measurement. Shared by bench_session.cpp and bench_measure.cpp.

#include <optional>
#include <vector>

#include "framegraph/scene/runtime.hpp"
#include "framegraph/truth/reference.hpp"
#include "tools/fg/bench_session.hpp"

namespace fg::cli::bench {

struct Session::Camera {
  scene::Runtime rt;
  bool moving = false;
  std::optional<std::vector<std::uint8_t>> output_mask;  // pixels the output is scored over
  int crop_x = -1, crop_y = -1, crop_w = 0, crop_h = 0;
  bool ref_crop_written = false;
};

}  // namespace fg::cli::bench
