#include "framegraph/core/builder.hpp"

#include <algorithm>
#include <memory>
#include <string>

namespace fg {

HistoryRef split_history_ref(std::string_view ref) {
  constexpr std::string_view kPrev = "@prev";
  const std::size_t at = ref.rfind(kPrev);
  if (at == std::string_view::npos || at == 0) return {ref, 0};
  const std::string_view digits = ref.substr(at + kPrev.size());
  if (digits.empty()) return {ref.substr(0, at), 1};
  std::uint32_t k = 0;
  for (char ch : digits) {
    if (ch < '0' || ch > '9') return {ref, 0};
    k = std::min<std::uint32_t>(k * 10 + static_cast<std::uint32_t>(ch - '0'), 255);
  }
  return k == 0 || digits.front() == '0' ? HistoryRef{ref, 0} : HistoryRef{ref.substr(0, at), k};
}

std::string history_suffix(std::uint32_t frames) {
  if (frames == 0) return {};
  return frames == 1 ? "@prev" : "@prev" + std::to_string(frames);
}

const ResourceDesc* GraphDesc::find_resource(const std::string& name) const {
  for (const auto& r : resources)
    if (r.name == name) return &r;
  return nullptr;
}

ResourceDesc* GraphDesc::find_resource(const std::string& name) {
  for (auto& r : resources)
    if (r.name == name) return &r;
  return nullptr;
}

const char* to_string(Resolution r) {
  switch (r) {
    case Resolution::fixed: return "fixed";
    case Resolution::display: return "display";
    case Resolution::render: return "render";
  }
  return "fixed";
}

Resolution GraphDesc::resolution_of(const ResourceDesc& first) const {
  const ResourceDesc* r = &first;
  // A chain longer than the resources has a cycle, which validation reports.
  for (std::size_t steps = 0; steps <= resources.size(); ++steps) {
    if (r->kind != ResourceKind::texture || !r->extent.relative) return Resolution::fixed;
    if (r->extent.relative_to.empty()) return r->extent.render ? Resolution::render : Resolution::display;
    r = find_resource(r->extent.relative_to);
    if (!r) return Resolution::fixed;
  }
  return Resolution::fixed;
}

ResourceDesc& ResourceBuilder::r() { return g_->resources[index_]; }

ResourceBuilder& ResourceBuilder::extent(std::uint32_t w, std::uint32_t h) {
  r().extent = ExtentDesc::fixed(w, h);
  return *this;
}
ResourceBuilder& ResourceBuilder::scale(float s) { return scale(s, s); }
ResourceBuilder& ResourceBuilder::scale(float sx, float sy) {
  auto& e = r().extent;
  e.relative = true;
  e.scale_x = sx;
  e.scale_y = sy;
  return *this;
}
ResourceBuilder& ResourceBuilder::render_scale(float s) {
  scale(s, s);
  r().extent.render = true;
  r().extent.relative_to.clear();
  return *this;
}
ResourceBuilder& ResourceBuilder::scale_of(const std::string& other, float s) {
  r().extent = ExtentDesc::scale_of(other, s);
  return *this;
}
ResourceBuilder& ResourceBuilder::mips(std::uint32_t n) {
  r().mips = n;
  return *this;
}
ResourceBuilder& ResourceBuilder::cube() {
  r().cube = true;
  r().layers = 6;
  return *this;
}
ResourceBuilder& ResourceBuilder::layers(std::uint32_t n) {
  r().layers = n;
  return *this;
}
ResourceBuilder& ResourceBuilder::cached(CacheUpdate update, std::uint32_t every) {
  r().cached = true;
  r().update = update;
  r().every = every;
  return *this;
}

ResourceBuilder& ResourceBuilder::history(FirstFrame first) {
  r().history = true;
  r().first_frame = first;
  return *this;
}
ResourceBuilder& ResourceBuilder::imported(ExternalState entry, ExternalState exit, bool keep_contents) {
  r().imported = true;
  r().entry = entry;
  r().exit = exit;
  r().keep_contents = keep_contents;
  return *this;
}
ResourceBuilder& ResourceBuilder::exported(ExternalState exit) {
  r().exported = true;
  r().exit = exit;
  return *this;
}
ResourceBuilder& ResourceBuilder::at(SourceLoc loc) {
  r().loc = std::move(loc);
  return *this;
}

ResourceBuilder& ResourceBuilder::reported() {
  r().reported = true;
  return *this;
}

PassDesc& PassBuilder::p() { return g_->passes[index_]; }

PassBuilder& PassBuilder::reported() {
  p().reported = true;
  return *this;
}

namespace {
// Passes usually read a few resources and write one: room for `room` at the first access, not a
// reallocation at each of the first ones. Made in place: no temporary to move in and destroy.
PassAccess* add_access(AccessList& list, ArenaAllocator<PassAccess>& arena, std::size_t room,
                       const std::string& resource, Access a, std::uint8_t prev, const std::string& slot) {
  if (list.capacity() == 0) {
    // Into the builder's arena, unless the list is on one already (a recycled list).
    if (!list.get_allocator().arena()) {
      if (!arena.arena()) arena = ArenaAllocator<PassAccess>(ListArena::Ref::make());
      // The empty heap list remade on the arena in place: a move assignment would swap the
      // allocators through two temporaries (45 instructions, at every pass's first read and write).
      std::destroy_at(&list);
      std::construct_at(&list, arena);
    }
    list.reserve(room);
  }
  PassAccess& x = list.emplace_back();
  x.resource = resource;
  x.access = a;
  x.prev = prev;
  x.declared_index = -1;
  x.slot = slot;
  return &x;
}

// An access by handle: the resource's name as declared, and its index as the hint.
// `declared`: the resources declared so far (a recycling builder's list holds recycled ones after them).
PassAccess* add_access(AccessList& list, ArenaAllocator<PassAccess>& arena, std::size_t room, const GraphDesc& g,
                       std::size_t declared, ResourceHandle resource, Access a, std::uint8_t prev,
                       const std::string& slot) {
  PassAccess* x = add_access(list, arena, room, std::string(), a, prev, slot);
  if (resource.index >= 0 && static_cast<std::size_t>(resource.index) < declared) {
    x->resource = g.resources[static_cast<std::size_t>(resource.index)].name;
    x->declared_index = resource.index;
  } else {
    x->resource = '#' + std::to_string(resource.index);  // no resource's name: '#' is not a name character
  }
  return x;
}
}  // namespace

PassBuilder& PassBuilder::read(const std::string& resource, Access a, const std::string& slot) {
  last_ = add_access(p().reads, *arena_, 2, resource, a, 0, slot);
  return *this;
}
PassBuilder& PassBuilder::read(ResourceHandle resource, Access a, const std::string& slot) {
  last_ = add_access(p().reads, *arena_, 2, *g_, *resources_, resource, a, 0, slot);
  return *this;
}
PassBuilder& PassBuilder::read_prev(ResourceHandle resource, Access a, const std::string& slot) {
  last_ = add_access(p().reads, *arena_, 2, *g_, *resources_, resource, a, 1, slot);
  return *this;
}
PassBuilder& PassBuilder::write(ResourceHandle resource, Access a, const std::string& slot) {
  last_ = add_access(p().writes, *arena_, 1, *g_, *resources_, resource, a, 0, slot);
  return *this;
}
PassBuilder& PassBuilder::read_prev(const std::string& resource, Access a, const std::string& slot) {
  last_ = add_access(p().reads, *arena_, 2, resource, a, 1, slot);
  return *this;
}
PassBuilder& PassBuilder::read_prev(const std::string& resource, std::uint32_t frames, Access a,
                                    const std::string& slot) {
  // Past 255: 255, which validation refuses as it refuses anything past kMaxHistoryDepth.
  last_ = add_access(p().reads, *arena_, 2, resource, a,
                     static_cast<std::uint8_t>(std::min<std::uint32_t>(frames, 255)), slot);
  return *this;
}
PassBuilder& PassBuilder::write(const std::string& resource, Access a, const std::string& slot) {
  last_ = add_access(p().writes, *arena_, 1, resource, a, 0, slot);
  return *this;
}
PassBuilder& PassBuilder::queue(Queue q) {
  p().queue = q;
  return *this;
}
PassBuilder& PassBuilder::async_compute(bool on) {
  p().async_compute = on;
  return *this;
}
PassBuilder& PassBuilder::side_effect(bool on) {
  p().side_effect = on;
  return *this;
}
PassBuilder& PassBuilder::param(const std::string& name, ParamValue v) {
  auto& params = p().params;
  if (auto it = params.find(name); it != params.end()) {
    it->second = std::move(v);
    return *this;
  }
  // A recycled pass's node of the same name, with its name's and value's buffers, if it had one.
  if (auto node = spare_params_->extract(name)) {
    node.mapped() = std::move(v);
    params.insert(std::move(node));
  } else {
    params.emplace(name, std::move(v));
  }
  return *this;
}
PassBuilder& PassBuilder::at(SourceLoc loc) {
  p().loc = std::move(loc);
  return *this;
}
PassBuilder& PassBuilder::access_at(SourceLoc loc) {
  if (last_) last_->loc = std::move(loc);
  return *this;
}

GraphBuilder::GraphBuilder(Extent2D output_size, std::string source) {
  g_.output_size = output_size;
  g_.source = std::move(source);
}

GraphBuilder::GraphBuilder(GraphDesc recycled, Extent2D output_size, std::string source)
    : g_(std::move(recycled)), recycling_(true) {
  g_.output_size = output_size;
  g_.schedule = Schedule::declaration;
  g_.source = std::move(source);
  // The short lists keep their buffers: emptied here, refilled as outputs are declared.
  g_.outputs.clear();
  g_.output_locs.clear();
}

void GraphBuilder::settle() const {
  if (!recycling_) return;
  g_.resources.erase(g_.resources.begin() + static_cast<std::ptrdiff_t>(resources_), g_.resources.end());
  g_.passes.erase(g_.passes.begin() + static_cast<std::ptrdiff_t>(passes_), g_.passes.end());
  recycling_ = false;
}

namespace {
// Room for the first resources and passes of a fresh description, taken at the first of each:
// a pipeline of up to 32 passes then takes one block for each list instead of growing through
// six, and a larger one skips the first five of its reallocations. build() trims what a smaller
// graph leaves. (64 measured faster at 100 passes, but with glibc's default thresholds it made
// every fresh 1000-pass declare + compile give the heap back and fault it in again: 1.05 ms
// against 0.43 ms. See the README's paragraph on the trim threshold.)
constexpr std::size_t kFirstRoom = 32;
}  // namespace

// A recycled element is declared over field by field: each is set to its default, its strings
// and lists emptied in place so that their buffers stay. What ResourceProps holds is assigned
// whole. A field added to ResourceDesc or PassDesc must be reset here (the size checks in
// graph.hpp stop the build until it is) and compared in tests/unit/test_recycle.cpp.
ResourceDesc& GraphBuilder::next_resource() {
  if (!recycling_ || resources_ == g_.resources.size()) {
    if (g_.resources.capacity() == 0) g_.resources.reserve(kFirstRoom);
    resources_ = g_.resources.size() + 1;
    return g_.resources.emplace_back();
  }
  ResourceDesc& r = g_.resources[resources_++];
  static_cast<ResourceProps&>(r) = ResourceProps{};
  r.name.clear();
  std::string relative_to = std::move(r.extent.relative_to);
  relative_to.clear();
  r.extent = ExtentDesc{};
  r.extent.relative_to = std::move(relative_to);
  r.mips = 1;
  r.reported = false;
  r.loc = {};
  return r;
}

PassDesc& GraphBuilder::next_pass() {
  if (!recycling_ || passes_ == g_.passes.size()) {
    if (g_.passes.capacity() == 0) g_.passes.reserve(kFirstRoom);
    passes_ = g_.passes.size() + 1;
    spare_params_.clear();
    return g_.passes.emplace_back();
  }
  PassDesc& p = g_.passes[passes_++];
  p.name.clear();
  p.type = {};
  p.queue = Queue::compute;
  // The params' nodes wait in spare_params_ for param() to take them by name; the last pass's
  // unclaimed ones go. A pass without params has no map to give.
  spare_params_.clear();
  if (!p.params.empty()) spare_params_.swap(p.params.map());
  p.reads.clear();
  p.writes.clear();
  p.side_effect = false;
  p.bypass = false;
  p.reported = false;
  p.async_compute = false;
  p.loc = {};
  return p;
}

ResourceBuilder GraphBuilder::texture(const std::string& name, Format format) {
  ResourceDesc& r = next_resource();
  r.name = name;
  r.kind = ResourceKind::texture;
  r.format = format;
  return ResourceBuilder(&g_, resources_ - 1);
}

ResourceBuilder GraphBuilder::buffer(const std::string& name, std::uint64_t bytes) {
  ResourceDesc& r = next_resource();
  r.name = name;
  r.kind = ResourceKind::buffer;
  r.buffer_bytes = bytes;
  return ResourceBuilder(&g_, resources_ - 1);
}

PassBuilder GraphBuilder::pass(const std::string& name, const std::string& type) {
  PassDesc& p = next_pass();
  p.name = name;
  p.type = type;
  return PassBuilder(&g_, passes_ - 1, &spare_params_, &arena_, &resources_);
}

GraphBuilder& GraphBuilder::output(const std::string& resource, SourceLoc loc) {
  g_.outputs.push_back(resource);
  g_.output_locs.push_back(std::move(loc));
  return *this;
}

GraphDesc GraphBuilder::build() && {
  settle();
  spare_params_.clear();
  // The lists hold the arena now: nothing of this builder touches it again.
  arena_ = {};
  g_.resources.shrink_to_fit();  // no move when the length is the capacity already
  g_.passes.shrink_to_fit();
  return std::move(g_);
}

GraphBuilder& GraphBuilder::render_scale(float scale, float max_scale, SourceLoc loc) {
  g_.render_scale = scale;
  g_.max_render_scale = max_scale;
  g_.render_scale_loc = std::move(loc);
  return *this;
}

GraphBuilder& GraphBuilder::output_size(Extent2D size) {
  g_.output_size = size;
  return *this;
}

}  // namespace fg
