#pragma once
// GraphBuilder: declare a graph in code. The YAML loader uses it too, so both paths produce the
// same GraphDesc.
//
//   fg::GraphBuilder b({1280, 720});
//   b.texture("hdr", fg::Format::rgba16f);
//   b.texture("taa_out", fg::Format::rgba16f).history();
//   b.pass("taa", "taa").read("hdr").read_prev("taa_out").write("taa_out", fg::Access::storage_write);
//   b.texture("probe", fg::Format::rgba16f).extent(64, 64).cached();  // written when stale only
//   b.output("taa_out");
//   fg::GraphDesc g = b.build();
//
// Reads and writes also take the handle texture() and buffer() give (`.handle()`), which spares
// validation a name lookup per access:
//
//   const fg::ResourceHandle hdr = b.texture("hdr", fg::Format::rgba16f).handle();
//   b.pass("tonemap").read(hdr).write(ldr);

#include <string>

#include "framegraph/core/graph.hpp"

namespace fg {

class GraphBuilder;

/// Fluent setters for one resource; valid until the next resource is declared.
class ResourceBuilder {
 public:
  ResourceBuilder& extent(std::uint32_t w, std::uint32_t h);
  ResourceBuilder& scale(float s);
  ResourceBuilder& scale(float sx, float sy);
  ResourceBuilder& scale_of(const std::string& other, float s);
  /// A scale of the graph's render size (GraphDesc::render_scale) rather than its display size.
  ResourceBuilder& render_scale(float s = 1.0f);
  ResourceBuilder& mips(std::uint32_t n);
  ResourceBuilder& layers(std::uint32_t n);
  /// A cube map: six layers, sampled as samplerCube (ResourceProps::cube).
  ResourceBuilder& cube();
  ResourceBuilder& history(FirstFrame first = FirstFrame::invalid);
  ResourceBuilder& imported(ExternalState entry = {}, ExternalState exit = {}, bool keep_contents = true);
  ResourceBuilder& exported(ExternalState exit = {});
  /// Kept across frames and rewritten only when stale (ResourceProps::cached): `cached()` goes
  /// stale on invalidation, `cached(CacheUpdate::once)` only on the first frame, and
  /// `cached(CacheUpdate::every, 8)` also every 8 frames.
  ResourceBuilder& cached(CacheUpdate update = CacheUpdate::on_change, std::uint32_t every = 0);
  ResourceBuilder& at(SourceLoc loc);
  /// Marks the resource as already diagnosed (see ResourceDesc::reported).
  ResourceBuilder& reported();
  /// The resource, for PassBuilder's reads and writes by handle.
  ResourceHandle handle() const { return {static_cast<int>(index_)}; }

 private:
  friend class GraphBuilder;
  ResourceBuilder(GraphDesc* g, std::size_t i) : g_(g), index_(i) {}
  ResourceDesc& r();
  GraphDesc* g_;
  std::size_t index_;
};

/// Fluent setters for one pass; valid until the next pass is declared.
class PassBuilder {
 public:
  /// Reads the current frame's contents of `resource`.
  PassBuilder& read(const std::string& resource, Access a = Access::sampled, const std::string& slot = {});
  /// Reads last frame's contents of a history resource (`resource@prev`).
  PassBuilder& read_prev(const std::string& resource, Access a = Access::sampled, const std::string& slot = {});
  /// Reads the contents of `frames` frames ago (`resource@prevK`, K = frames; 1 is `@prev`).
  /// 0 reads this frame's contents, as read() does; validation refuses more than kMaxHistoryDepth.
  PassBuilder& read_prev(const std::string& resource, std::uint32_t frames, Access a = Access::sampled,
                         const std::string& slot = {});
  /// Writes `resource`, making a new version of it.
  PassBuilder& write(const std::string& resource, Access a = Access::storage_write, const std::string& slot = {});
  /// The same by handle, from this builder's texture() or buffer(): the access names the resource
  /// as declared, and validation need not look the name up. A handle that is none of this
  /// builder's resources reads as the undefined resource `#N` (N its index).
  PassBuilder& read(ResourceHandle resource, Access a = Access::sampled, const std::string& slot = {});
  PassBuilder& read_prev(ResourceHandle resource, Access a = Access::sampled, const std::string& slot = {});
  PassBuilder& write(ResourceHandle resource, Access a = Access::storage_write, const std::string& slot = {});
  PassBuilder& queue(Queue q);
  /// Submits the pass on the compute queue (PassDesc::async_compute).
  PassBuilder& async_compute(bool on = true);
  PassBuilder& side_effect(bool on = true);
  PassBuilder& param(const std::string& name, ParamValue v);
  PassBuilder& at(SourceLoc loc);
  /// Marks the pass as already diagnosed (see PassDesc::reported).
  PassBuilder& reported();
  /// Sets the location of the most recently added read or write.
  PassBuilder& access_at(SourceLoc loc);

 private:
  friend class GraphBuilder;
  using Params = std::map<std::string, ParamValue>;
  PassBuilder(GraphDesc* g, std::size_t i, Params* spare_params, ArenaAllocator<PassAccess>* arena,
              const std::size_t* resources)
      : g_(g), index_(i), spare_params_(spare_params), arena_(arena), resources_(resources) {}
  PassDesc& p();
  GraphDesc* g_;
  std::size_t index_;
  PassAccess* last_ = nullptr;
  Params* spare_params_;  // the builder's: a recycled pass's params, their map nodes taken over by name
  ArenaAllocator<PassAccess>* arena_;  // the builder's: where new access lists go
  const std::size_t* resources_;       // the builder's: how many resources are declared so far
};

/// Declares resources, passes and outputs, in order. Validation happens at compile time, so the
/// builder accepts anything and never throws.
///
/// The passes' access lists it makes come from an arena of its own (fg::ListArena), in chunks
/// rather than one allocation per list. Each list holds the arena, so the lists stay valid
/// wherever they are moved; a copy of the description has its lists on the heap.
class GraphBuilder {
 public:
  explicit GraphBuilder(Extent2D output_size = {1920, 1080}, std::string source = {});
  /// Declares into the storage of a description that is no longer needed, such as last frame's:
  /// each resource and pass declared takes over one of `recycled`'s, in order, with its name's
  /// buffer, its access lists' capacity and its params' map nodes, so declaring a graph of the
  /// same shape again allocates nothing. What is declared is exactly what a fresh builder would
  /// hold; nothing of `recycled`'s contents survives. An engine that rebuilds its graph every
  /// frame hands each frame's description to the next frame's builder. peek() and edit() give up
  /// the recycled elements not yet declared over. The recycled description is overwritten in
  /// place: pointers and references into it do not survive (a CompiledGraph keeps none).
  GraphBuilder(GraphDesc recycled, Extent2D output_size, std::string source = {});

  ResourceBuilder texture(const std::string& name, Format format);
  ResourceBuilder buffer(const std::string& name, std::uint64_t bytes);
  /// Declares a pass. `type` is a registry key, or empty for an abstract pass.
  PassBuilder pass(const std::string& name, const std::string& type = {});
  GraphBuilder& output(const std::string& resource, SourceLoc loc = {});
  GraphBuilder& output_size(Extent2D size);
  /// The render size as a scale of the display size, and the largest scale it may be switched to
  /// while the graph runs (0: `scale`).
  GraphBuilder& render_scale(float scale, float max_scale = 0.0f, SourceLoc loc = {});

  const GraphDesc& peek() const {
    settle();
    return g_;
  }
  GraphDesc& edit() {
    settle();
    return g_;
  }
  /// Hands the description over with its lists trimmed to their length: their capacity, grown by
  /// doubling while declaring, would otherwise stay allocated for as long as the graph lives.
  /// Recycled elements not declared over are freed; a graph recycled at the same shape already
  /// has lists of its length, and keeps them where they are.
  GraphDesc build() &&;
  GraphDesc build() const& {
    settle();
    return g_;
  }

 private:
  ResourceDesc& next_resource();
  PassDesc& next_pass();
  // Drops the recycled elements not declared over, so that g_ is what was declared.
  void settle() const;

  // While recycling, g_'s lists hold what was declared, the first resources_ and passes_ of
  // them, then the recycled elements still to be declared over; settle() ends that. Mutable so
  // that peek() can settle: what it shows does not change.
  mutable GraphDesc g_;
  mutable bool recycling_ = false;
  std::size_t resources_ = 0;
  std::size_t passes_ = 0;
  PassBuilder::Params spare_params_;  // the params of the recycled pass the last pass took over
  // The access lists this builder makes (arena.hpp): the arena is made at the first and shared by
  // those lists.
  ArenaAllocator<PassAccess> arena_;
};

}  // namespace fg
