// GpuGraph's cached resources: their first-frame setup, explicit invalidation, and what the last
// frame ran. Which are stale each frame is detail::CacheTracker's.
#include "framegraph/vk/detail/gpu_graph_impl.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::vk {

// A cached image has never been written on the first frame: it is moved from UNDEFINED into the
// layout both plans start it in, so the full plan's first barrier finds it where it expects.
void GpuGraph::start_cached(VkCommandBuffer cmd, int phase) {
  const auto& phys = plan_.lifetimes.phys;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    if (phys[i].role != Role::cached) continue;
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
    const BoundImage* img = impl_->res.image(static_cast<int>(i), phase);
    if (r.kind != ResourceKind::texture || !img) continue;
    image_barrier(cmd, img->image, aspect_of(r.format), VK_IMAGE_LAYOUT_UNDEFINED,
                  to_vk(plan_.barriers.initial_layout[i]), VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT);
  }
}

bool GpuGraph::invalidate_cached(const std::string& name, const std::string& reason) {
  return ok_ && impl_->cache.invalidate(name, reason);
}

void GpuGraph::invalidate_all_cached(const std::string& reason) {
  if (ok_) impl_->cache.invalidate_all(reason);
}

const std::vector<PassRun>& GpuGraph::last_frame_runs() const { return impl_->runs; }

}  // namespace fg::vk
