#include "passes/scene/scene_graph.hpp"

namespace fg::passes {

void add_scene_passes(GraphBuilder& b, bool jitter, bool motion) {
  auto g = b.pass("gbuffer", "scene.gbuffer");
  g.queue(Queue::graphics)
      .param("jitter", {jitter, {}})
      .write("depth", Access::depth_write, "depth")
      .write("normal", Access::color, "normal")
      .write("albedo", Access::color, "albedo");
  if (motion) g.write("motion", Access::color, "motion");
  b.pass("lighting", "scene.lighting")
      .read("depth", Access::sampled, "depth")
      .read("normal", Access::sampled, "normal")
      .read("albedo", Access::sampled, "albedo")
      .write("hdr", Access::storage_write, "color");
}

}  // namespace fg::passes
