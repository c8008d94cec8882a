#include "framegraph/vk/cost_capture.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/shader_variants.hpp"

namespace fg::vk {
namespace {

constexpr VkDeviceSize kFirstCountBytes = VkDeviceSize{32} << 20;
constexpr std::uint32_t kFirstCountSets = 1024;
constexpr VkDeviceSize kFallbackBytes = 256;
constexpr VkQueryPipelineStatisticFlags kStatistics = VK_QUERY_PIPELINE_STATISTIC_VERTEX_SHADER_INVOCATIONS_BIT |
                                                      VK_QUERY_PIPELINE_STATISTIC_FRAGMENT_SHADER_INVOCATIONS_BIT |
                                                      VK_QUERY_PIPELINE_STATISTIC_COMPUTE_SHADER_INVOCATIONS_BIT;

std::string key_of(const ComputeRecipe& r) {
  std::ostringstream k;
  k << "c" << r.counting << ":" << r.push_bytes << ":";
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint32_t x : r.spirv) h = (h ^ x) * 1099511628211ull;
  k << h << ":" << r.spirv.size() << ":";
  for (auto s : r.spec) k << s << ",";
  k << ":";
  for (auto s : r.kinds) k << s << ",";
  return k.str();
}

}  // namespace

CostCapture::CostCapture(Context& ctx, bool count_loops) : ctx_(ctx), previous_(ctx.observer()), count_(count_loops) {
  VkDevice dev = ctx.device();
  if (count_) {
    const VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = 1;
    li.pBindings = &b;
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &l), "vkCreateDescriptorSetLayout");
    count_layout_ = Unique<VkDescriptorSetLayout>(
        l, [dev](VkDescriptorSetLayout x) { vkDestroyDescriptorSetLayout(dev, x, nullptr); });
    grow_counts(kFirstCountBytes);
  }
  ctx.set_observer(this);
}

CostCapture::~CostCapture() {
  if (ctx_.device()) vkDeviceWaitIdle(ctx_.device());
  ctx_.set_observer(previous_);
}

VkDescriptorSet CostCapture::count_set(VkDeviceSize offset, VkDeviceSize bytes) {
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = count_pool_.get();
  ai.descriptorSetCount = 1;
  const VkDescriptorSetLayout l = count_layout_.get();
  ai.pSetLayouts = &l;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(ctx_.device(), &ai, &set), "vkAllocateDescriptorSets");
  const VkDescriptorBufferInfo bi{counts_.get(), offset, bytes};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = 0;
  w.descriptorCount = 1;
  w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  w.pBufferInfo = &bi;
  vkUpdateDescriptorSets(ctx_.device(), 1, &w, 0, nullptr);
  return set;
}

void CostCapture::grow_counts(VkDeviceSize bytes) {
  counts_ = HostBuffer(ctx_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(counts_.data(), 0, counts_.size());
  high_water_ = 0;
}

int CostCapture::add_program(CapturedProgram p, const std::string& key) {
  if (const auto it = program_keys_.find(key); it != program_keys_.end()) return it->second;
  programs_.push_back(std::move(p));
  return program_keys_[key] = static_cast<int>(programs_.size() - 1);
}

void CostCapture::compute_program(VkPipeline pipeline, VkPipelineLayout layout, const ComputeRecipe& recipe) {
  CapturedProgram p;
  p.compute = recipe;
  p.shader = built_shader_name(recipe.spirv);
  if (auto info = reflect_spirv(recipe.spirv)) p.info = std::move(*info);
  by_pipeline_[pipeline] = add_program(std::move(p), key_of(recipe));
  layouts_[pipeline] = layout;
}

void CostCapture::graphics_program(VkPipeline pipeline, const GraphicsRecipe& recipe) {
  CapturedProgram p;
  p.graphics = true;
  p.draw = recipe;
  std::string key = "g";
  for (const auto& stage : recipe.stages) {
    const std::string name = built_shader_name(stage);
    p.shader += (p.shader.empty() ? "" : "+") + (name.empty() ? std::string("?") : name);
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t x : stage) h = (h ^ x) * 1099511628211ull;
    key += ':' + std::to_string(h);
  }
  // The same shaders with other attachment formats are other programs: the pipeline tells them apart.
  key += ':' + std::to_string(reinterpret_cast<std::uintptr_t>(pipeline));
  by_pipeline_[pipeline] = add_program(std::move(p), key);
}

void CostCapture::descriptor_set(VkDescriptorSet set, std::vector<BoundBytes> bindings) {
  sets_[set] = std::move(bindings);
}

void CostCapture::frame_begin(VkCommandBuffer cmd, std::uint64_t frame) {
  VkDevice dev = ctx_.device();
  frame_ = {};
  frame_.frame = frame;
  frame_.counted = count_;
  in_pass_ = false;
  pipeline_ = VK_NULL_HANDLE;
  set_ = VK_NULL_HANDLE;
  regions_.clear();
  if (count_) {
    // The last frame asked for more room than there was: this one gets it.
    if (overflow_ && needed_ > counts_.size()) grow_counts(needed_ + needed_ / 2);
    std::memset(counts_.data(), 0, static_cast<std::size_t>(std::min(high_water_, counts_.size())));
    if (!count_pool_ || (overflow_ && count_sets_ + 1 >= count_sets_cap_)) {
      count_sets_cap_ = std::max(kFirstCountSets, 2 * (count_sets_ + 1));
      const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, count_sets_cap_};
      VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
      pi.maxSets = count_sets_cap_;
      pi.poolSizeCount = 1;
      pi.pPoolSizes = &size;
      VkDescriptorPool pool = VK_NULL_HANDLE;
      check(vkCreateDescriptorPool(dev, &pi, nullptr, &pool), "vkCreateDescriptorPool");
      count_pool_ =
          Unique<VkDescriptorPool>(pool, [dev](VkDescriptorPool x) { vkDestroyDescriptorPool(dev, x, nullptr); });
    } else {
      check(vkResetDescriptorPool(dev, count_pool_.get(), 0), "vkResetDescriptorPool");
    }
    // The buffer's first bytes take the counts of dispatches that find no room (the frame is then
    // counted again, with more): no region starts there.
    fallback_set_ = count_set(0, kFallbackBytes);
    count_sets_ = 0;
    used_ = kFallbackBytes;
    needed_ = 0;
    overflow_ = false;
  }
  if (ctx_.pipeline_statistics()) {
    if (!queries_ || query_cap_ < 64) {
      query_cap_ = 256;
      VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qi.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
      qi.queryCount = query_cap_;
      qi.pipelineStatistics = kStatistics;
      VkQueryPool pool = VK_NULL_HANDLE;
      check(vkCreateQueryPool(dev, &qi, nullptr, &pool), "vkCreateQueryPool");
      queries_ = Unique<VkQueryPool>(pool, [dev](VkQueryPool x) { vkDestroyQueryPool(dev, x, nullptr); });
    }
    vkCmdResetQueryPool(cmd, queries_.get(), 0, query_cap_);
  }
}

void CostCapture::pass_begin(VkCommandBuffer cmd, const PassInfo& info) {
  CapturedPass p;
  p.name = info.name;
  p.type = info.type;
  p.bytes_read = info.bytes_read;
  p.bytes_written = info.bytes_written;
  p.color_targets = info.color_targets;
  const auto index = static_cast<std::uint32_t>(frame_.passes.size());
  p.statistics = queries_ && index < query_cap_;
  if (p.statistics) vkCmdBeginQuery(cmd, queries_.get(), index, 0);
  frame_.passes.push_back(std::move(p));
  in_pass_ = true;
}

void CostCapture::pass_end(VkCommandBuffer cmd) {
  if (!frame_.passes.empty() && frame_.passes.back().statistics)
    vkCmdEndQuery(cmd, queries_.get(), static_cast<std::uint32_t>(frame_.passes.size() - 1));
  in_pass_ = false;
  pipeline_ = VK_NULL_HANDLE;
  set_ = VK_NULL_HANDLE;
}

void CostCapture::frame_end(VkCommandBuffer) {}

void CostCapture::bound(VkCommandBuffer, VkPipeline pipeline, VkDescriptorSet set) {
  pipeline_ = pipeline;
  set_ = set;
}

void CostCapture::bound_graphics(VkCommandBuffer, VkPipeline pipeline) {
  if (!in_pass_) return;
  const auto it = by_pipeline_.find(pipeline);
  if (it == by_pipeline_.end()) return;
  auto& list = frame_.passes.back().graphics_programs;
  if (std::find(list.begin(), list.end(), it->second) == list.end()) list.push_back(it->second);
}

void CostCapture::dispatch(VkCommandBuffer cmd, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  if (!in_pass_) return;
  const auto it = by_pipeline_.find(pipeline_);
  if (it == by_pipeline_.end()) return;  // a program made before the capture observed the context
  const CapturedProgram& prog = programs_[static_cast<std::size_t>(it->second)];
  CapturedDispatch d;
  d.program = it->second;
  d.groups[0] = x, d.groups[1] = y, d.groups[2] = z;
  const std::uint64_t invocations =
      std::uint64_t{x} * y * z * prog.info.local_size[0] * prog.info.local_size[1] * prog.info.local_size[2];
  if (const auto s = sets_.find(set_); s != sets_.end())
    for (const auto& b : s->second) {
      const auto decl = std::find_if(prog.info.bindings.begin(), prog.info.bindings.end(),
                                     [&](const SpirvBinding& sb) { return sb.set == 0 && sb.binding == b.binding; });
      const bool reads = decl == prog.info.bindings.end() || decl->reads;
      const bool writes = decl != prog.info.bindings.end() && decl->writes;
      if (reads) d.bytes_read += b.bytes;
      // An invocation writes its own texels: no more than the dispatch covers.
      if (writes) d.bytes_written += b.texel_column ? std::min(b.bytes, invocations * b.texel_column) : b.bytes;
    }
  auto& pass = frame_.passes.back();
  if (count_ && prog.compute.counting && !prog.info.loops.empty()) {
    Region r;
    r.pass = frame_.passes.size() - 1;
    r.dispatch = pass.dispatches.size();
    const std::uint32_t local = prog.info.local_size[0] * prog.info.local_size[1] * prog.info.local_size[2];
    // The shader indexes the counts by loop id (shaders/common/cost.glsl).
    r.loops = static_cast<std::uint32_t>(prog.info.loops.back().id + 1);
    r.groups = x * y * z;
    r.w64 = (local + 63) / 64;
    r.w32 = (local + 31) / 32;
    const VkDeviceSize bytes = VkDeviceSize{r.loops} * r.groups * (r.w64 + r.w32) * sizeof(std::uint32_t);
    const VkDeviceSize align = std::max<VkDeviceSize>(ctx_.properties().limits.minStorageBufferOffsetAlignment, 16);
    const VkDeviceSize offset = (used_ + align - 1) / align * align;
    // One set is the fallback's.
    const bool fits = offset + bytes <= counts_.size() && count_sets_ + 1 < count_sets_cap_ && bytes > 0;
    needed_ = std::max(needed_, offset + bytes);
    ++count_sets_;
    if (!fits) overflow_ = true;
    const VkDescriptorSet set = fits ? count_set(offset, bytes) : fallback_set_;
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layouts_[pipeline_], 1, 1, &set, 0, nullptr);
    if (fits) {
      r.offset = offset;
      used_ = offset + bytes;
      high_water_ = std::max(high_water_, used_);
      regions_.push_back(r);
    }
  }
  pass.dispatches.push_back(std::move(d));
}

bool CostCapture::read_frame(CapturedFrame& out) {
  check(vkDeviceWaitIdle(ctx_.device()), "vkDeviceWaitIdle");
  if (overflow_) return false;
  if (queries_ && !frame_.passes.empty()) {
    const auto n = static_cast<std::uint32_t>(std::min<std::size_t>(frame_.passes.size(), query_cap_));
    std::vector<std::uint64_t> v(3 * std::size_t{n});
    const VkResult r = vkGetQueryPoolResults(ctx_.device(), queries_.get(), 0, n, v.size() * sizeof(std::uint64_t),
                                             v.data(), 3 * sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT);
    if (r == VK_SUCCESS)
      for (std::uint32_t i = 0; i < n; ++i) {
        auto& p = frame_.passes[i];
        // In the order of the flags' bits: vertex, fragment, compute.
        p.vertex_invocations = v[3 * std::size_t{i}];
        p.fragment_invocations = v[3 * std::size_t{i} + 1];
        p.compute_invocations = v[3 * std::size_t{i} + 2];
      }
    else
      for (auto& p : frame_.passes) p.statistics = false;
  }
  const auto* counts = static_cast<const std::uint32_t*>(counts_.data());
  for (const Region& r : regions_) {
    auto& d = frame_.passes[r.pass].dispatches[r.dispatch];
    const std::uint32_t* base = counts + r.offset / sizeof(std::uint32_t);
    const std::size_t per_loop = std::size_t{r.groups} * (r.w64 + r.w32);
    const CapturedProgram& prog = programs_[static_cast<std::size_t>(d.program)];
    for (const auto& mark : prog.info.loops) {
      const std::uint32_t* at = base + static_cast<std::size_t>(mark.id) * per_loop;
      double sum64 = 0, sum32 = 0;
      const std::size_t n64 = std::size_t{r.groups} * r.w64, n32 = std::size_t{r.groups} * r.w32;
      for (std::size_t i = 0; i < n64; ++i) sum64 += at[i];
      for (std::size_t i = 0; i < n32; ++i) sum32 += at[n64 + i];
      d.trips64.push_back(n64 ? sum64 / static_cast<double>(n64) : 0.0);
      d.trips32.push_back(n32 ? sum32 / static_cast<double>(n32) : 0.0);
    }
  }
  out = frame_;
  out.programs = programs_;
  return true;
}

}  // namespace fg::vk
