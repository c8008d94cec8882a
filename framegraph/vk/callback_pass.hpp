#pragma once
// One-off passes from a lambda, for engine code that wants no schema file (the callback passes of
// skaarj's FrameGraph): the slots are declared inline, the pass is added to a graph and its
// implementation to a library in one call. The slots still become a schema, so the pass is
// checked, scheduled and synchronised exactly like a registered type.
//
//   fg::vk::add_callback_pass(builder, lib, "blur",
//       {{"src", "hdr"}}, {{"dst", "blurred", fg::Access::storage_write}},
//       [](fg::vk::CreateContext& cc) -> fg::vk::RecordFn {
//         const auto src = cc.input("src"), dst = cc.output("dst");  // resolved once
//         auto pipeline = std::make_shared<MyPipeline>(cc.ctx);       // built once
//         return [=](fg::vk::RecordContext& rc) { pipeline->dispatch(rc, src, dst); };
//       });

#include <functional>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::vk {

/// One slot of a callback pass and the resource bound to it.
struct CallbackSlot {
  std::string slot;
  std::string resource;
  Access access = Access::sampled;
  /// Inputs: how many frames back it reads (0: this frame's, 1: `resource@prev`, K: `resource@prevK`).
  std::uint8_t prev = 0;
  ResourceKind kind = ResourceKind::texture;
};

/// What a callback pass records each frame.
using RecordFn = std::function<void(RecordContext&)>;
/// Called once when the graph is built on a device: resolve slots, build pipelines, and return
/// what records each frame.
using CallbackCreate = std::function<RecordFn(CreateContext&)>;

/// Declares pass `name` on `b` with the given slots and implements it in `lib` as the type
/// `callback.<name>` (in family `callback`). Returns the pass's builder for further settings
/// (side_effect, queue). Throws RegistrationError when `lib` already has that type.
PassBuilder add_callback_pass(GraphBuilder& b, PassLibrary& lib, const std::string& name,
                              std::vector<CallbackSlot> inputs, std::vector<CallbackSlot> outputs,
                              CallbackCreate create);

}  // namespace fg::vk
