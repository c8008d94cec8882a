#pragma once
// The device side of a plan's resources: usage flags from every declared access, the memory
// requirements the compiler places with, heaps allocated per the memory plan, and images and
// buffers bound at their planned offsets. History copies that share memory are one image: this
// frame's current copy is next frame's previous one, and with N copies (`@prev` .. `@prev{N-1}`)
// the N allocations rotate through the N slots, one step a frame. A per-frame import is its ring of engine
// images, one of which is bound at a time (select).

#include <array>
#include <map>
#include <memory>
#include <string>
#include <set>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::vk::detail {

class GraphResources : public PassResources {
 public:
  /// Usage flags for every resource of `g` from its accesses, plus transfers (readback, clears).
  GraphResources(Context& ctx, const GraphDesc& g);

  /// Size and alignment of `r` on this device (an image or buffer is created and queried).
  MemoryRequirements requirements(const ResolvedResource& r);

  /// Imported textures bound per frame (GpuGraphOptions::per_frame_imports), each with its ring
  /// of engine images; check_imports and create take them from here, not from `imports`.
  /// Every resource exclusive to one queue family (a graph compiled with one queue).
  void share_nothing() { shared_.assign(shared_.size(), 0); }
  void set_per_frame(std::map<std::string, std::vector<ImportedImage>> rings) { per_frame_ = std::move(rings); }
  bool per_frame(const std::string& name) const { return per_frame_.count(name) > 0; }
  std::size_t per_frame_count() const { return per_frame_.size(); }
  /// Reports every imported resource of `plan` that `imports` (or its ring) gives no usable
  /// image for (the caller's problem, reported against `source`). Allocates nothing.
  void check_imports(const CompiledGraph& plan, const std::map<std::string, ImportedImage>& imports,
                     const std::string& source, Diagnostics& diags) const;
  /// Allocates the plan's heaps and creates every physical resource in them; the imports must
  /// have passed check_imports.
  void create(const CompiledGraph& plan, const std::map<std::string, ImportedImage>& imports);

  std::uint64_t allocated_bytes() const { return allocated_bytes_; }
  /// The image or buffer a physical resource uses on a frame phase; nullptr when it has none.
  const BoundImage* image(int physical, int phase) const;
  const BoundBuffer* buffer(int physical, int phase) const;
  /// The phase of frame `frame_index` (FrameInfo::phase); set by create.
  int phase_of(std::uint64_t frame_index) const {
    return static_cast<int>(frame_index % static_cast<std::uint64_t>(phases_));
  }
  int phases() const override { return phases_; }

  const BoundImage* image(const SlotRef& s, int phase) const override { return image(s.physical, phase); }
  const BoundBuffer* buffer(const SlotRef& s, int phase) const override { return buffer(s.physical, phase); }
  bool history_valid(const SlotRef& s, const FrameInfo& frame) const override;
  Extent2D extent(const SlotRef& s, const FrameInfo& frame) const override;
  std::uint32_t ring_size(const SlotRef& s) const override;
  std::uint32_t ring_position(const SlotRef& s) const override;
  const BoundImage* ring_image(const SlotRef& s, std::uint32_t k) const override;
  /// Where `image` is in a per-frame import's ring; -1 when it is not in it (or `physical` is
  /// not a per-frame import).
  int find_in_ring(int physical, VkImage image) const;
  /// Makes ring image `k` the one a per-frame import is, from now on, on every phase.
  void select(int physical, std::uint32_t k);
  /// Marks a `@prev` physical copy as holding a valid frame from the first frame on (its contents
  /// were carried over from another graph).
  void set_carried(int physical) {
    if (physical >= 0) carried_.insert(physical);
  }

 private:
  std::set<int> carried_;
  std::map<std::string, std::vector<ImportedImage>> per_frame_;
  struct OwnedImage {
    Unique<VkImage> image;
    Unique<VkImageView> view;
    std::vector<Unique<VkImageView>> mip_views;
    Unique<VkImageView> array_view;
    std::vector<Unique<VkImageView>> array_mip_views;
    Unique<VkImageView> cube_view;
    BoundImage bound;
  };
  struct OwnedBuffer {
    Unique<VkBuffer> buffer;
    BoundBuffer bound;
  };

  VkImageCreateInfo image_info(const ResolvedResource& r, std::size_t logical) const;
  VkBufferCreateInfo buffer_info(const ResolvedResource& r, std::size_t logical) const;
  void allocate_heaps(const MemoryPlan& mem);
  // The engine's image as a pass sees it; its index into images_.
  int import_image(const ResolvedResource& r, const ImportedImage& given);
  int create_image(const ResolvedResource& r, std::size_t logical, VkDeviceMemory m, VkDeviceSize offset);
  int create_buffer(const ResolvedResource& r, std::size_t logical, VkDeviceMemory m, VkDeviceSize offset);

  Context& ctx_;
  const CompiledGraph* plan_ = nullptr;
  std::map<std::string, std::size_t> index_;  // logical resource by name
  // Concurrent sharing between the main and the compute queue family for shared_[logical].
  template <typename Info>
  void share(Info& ci, std::size_t logical) const {
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    if (logical < shared_.size() && shared_[logical]) {
      ci.sharingMode = VK_SHARING_MODE_CONCURRENT;
      ci.queueFamilyIndexCount = 2;
      ci.pQueueFamilyIndices = families_;
    }
  }
  std::vector<unsigned char> shared_;  // per logical: used by passes on both queues
  std::uint32_t families_[2] = {0, 0};
  std::vector<VkImageUsageFlags> img_usage_;   // per logical
  std::vector<VkBufferUsageFlags> buf_usage_;  // per logical
  std::vector<std::uint32_t> type_bits_;       // per logical, from the requirements query
  VkDeviceSize granularity_ = 1;

  std::vector<Unique<VkDeviceMemory>> memories_;
  int phases_ = 2;                                        // FrameInfo::phase runs through 0 .. phases_ - 1
  std::vector<std::vector<VkDeviceMemory>> heap_memory_;  // per heap, per phase
  std::vector<std::unique_ptr<OwnedImage>> images_;
  std::vector<std::unique_ptr<OwnedBuffer>> buffers_;
  std::vector<std::vector<int>> phys_image_;     // per physical, per phase: index into images_ or -1
  std::vector<std::vector<int>> phys_buffer_;    // per physical, per phase: index into buffers_ or -1
  std::vector<std::vector<int>> ring_;           // per physical: a per-frame import's images_, else empty
  std::vector<std::uint32_t> ring_position_;     // per physical: which of ring_ is bound now
  std::uint64_t allocated_bytes_ = 0;
};

}  // namespace fg::vk::detail
