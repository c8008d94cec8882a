#include "framegraph/vk/compute.hpp"

#include <functional>

#include "framegraph/core/format.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/shader_overrides.hpp"
#include "framegraph/vk/shader_variants.hpp"
#include "framegraph/vk/spirv.hpp"

namespace fg::vk {

namespace {

VkDescriptorType descriptor_type(ComputeBinding::Kind k) {
  switch (k) {
    case ComputeBinding::Kind::sampled:
      return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    case ComputeBinding::Kind::storage_image:
      return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    case ComputeBinding::Kind::storage_buffer:
      return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    case ComputeBinding::Kind::uniform_buffer:
      return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  }
  return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
}

Unique<VkSampler> make_sampler(Context& ctx, VkFilter filter) {
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = filter;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler = VK_NULL_HANDLE;
  check(vkCreateSampler(ctx.device(), &si, nullptr, &sampler), "vkCreateSampler");
  return Unique<VkSampler>(sampler, [d = ctx.device()](VkSampler s) { vkDestroySampler(d, s, nullptr); });
}

const char* kind_name(ComputeBinding::Kind k) {
  switch (k) {
    case ComputeBinding::Kind::sampled:
      return "a sampled image";
    case ComputeBinding::Kind::storage_image:
      return "a storage image";
    case ComputeBinding::Kind::storage_buffer:
      return "a storage buffer";
    case ComputeBinding::Kind::uniform_buffer:
      return "a uniform buffer";
  }
  return "?";
}

const char* kind_name(SpirvBinding::Kind k) {
  switch (k) {
    case SpirvBinding::Kind::sampled_image:
      return "a sampled image";
    case SpirvBinding::Kind::storage_image:
      return "a storage image";
    case SpirvBinding::Kind::storage_buffer:
      return "a storage buffer";
    case SpirvBinding::Kind::uniform_buffer:
      return "a uniform buffer";
    case SpirvBinding::Kind::sampler:
      return "a sampler";
    case SpirvBinding::Kind::other:
      break;
  }
  return "a descriptor of a kind the passes do not bind";
}

bool same_kind(ComputeBinding::Kind ours, SpirvBinding::Kind theirs) {
  switch (ours) {
    case ComputeBinding::Kind::sampled:
      return theirs == SpirvBinding::Kind::sampled_image;
    case ComputeBinding::Kind::storage_image:
      return theirs == SpirvBinding::Kind::storage_image;
    case ComputeBinding::Kind::storage_buffer:
      return theirs == SpirvBinding::Kind::storage_buffer;
    case ComputeBinding::Kind::uniform_buffer:
      return theirs == SpirvBinding::Kind::uniform_buffer;
  }
  return false;
}

}  // namespace

std::vector<std::string> interface_problems(const SpirvInfo& shader, const std::vector<ComputeBinding::Kind>& kinds,
                                            std::uint32_t push_bytes) {
  std::vector<std::string> out;
  std::vector<bool> declared(kinds.size(), false);
  for (const auto& b : shader.bindings) {
    const std::string what = "binding " + std::to_string(b.binding) + (b.name.empty() ? "" : " ('" + b.name + "')");
    if (b.set != 0) {
      out.push_back("the shader declares " + what + " in set " + std::to_string(b.set) +
                    "; a compute pass binds set 0 alone");
      continue;
    }
    if (b.count != 1)
      out.push_back("the shader declares " + what + " as an array of " +
                    (b.count == 0 ? std::string("unsized length") : std::to_string(b.count)) +
                    " descriptors; a compute pass binds one descriptor a binding");
    if (b.binding >= kinds.size()) {
      out.push_back("the shader declares " + what + " (" + kind_name(b.kind) + "), but the pass binds " +
                    std::to_string(kinds.size()) + " resource(s), bindings 0.." +
                    (kinds.empty() ? std::string("none") : std::to_string(kinds.size() - 1)));
      continue;
    }
    declared[b.binding] = true;
    if (!same_kind(kinds[b.binding], b.kind))
      out.push_back(what + ": the pass binds " + kind_name(kinds[b.binding]) + ", the shader declares " +
                    kind_name(b.kind));
  }
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (!declared[i])
      out.push_back("binding " + std::to_string(i) + ": the pass binds " + kind_name(kinds[i]) +
                    ", which the shader does not declare");
  if (shader.push_constant_bytes > push_bytes)
    out.push_back("the shader's push-constant block is " + std::to_string(shader.push_constant_bytes) +
                  " bytes, the pass pushes " + std::to_string(push_bytes));
  return out;
}

std::string shader_label(std::span<const std::uint32_t> spirv) {
  if (std::string name = built_shader_name(spirv); !name.empty()) return "shader " + name;
  if (std::string path = override_path(spirv); !path.empty()) return "shader " + path + " (reloaded)";
  return "the shader";
}

Unique<VkShaderModule> make_shader_module(VkDevice device, std::span<const std::uint32_t> spirv) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = spirv.size() * sizeof(std::uint32_t);
  ci.pCode = spirv.data();
  VkShaderModule m = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &ci, nullptr, &m), "vkCreateShaderModule");
  return Unique<VkShaderModule>(m, [device](VkShaderModule x) { vkDestroyShaderModule(device, x, nullptr); });
}

Unique<VkShaderModule> make_shader_module(Context& ctx, std::span<const std::uint32_t> spirv) {
  return make_shader_module(ctx.device(), spirv);
}

Extent2D local_size(std::span<const std::uint32_t> spirv) {
  const auto info = reflect_spirv(spirv);
  if (!info || !info->has_local_size) return {8, 8};
  return {info->local_size[0], info->local_size[1]};
}

Unique<VkPipeline> make_compute_pipeline(VkDevice device, std::span<const std::uint32_t> spirv, VkPipelineLayout layout,
                                         const SpecById& spec, VkPipelineCreateFlags flags) {
  auto module = make_shader_module(device, spirv);
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<std::uint32_t> data;
  for (const auto& [id, bits] : spec) {
    entries.push_back({id, static_cast<std::uint32_t>(data.size() * sizeof(std::uint32_t)), sizeof(std::uint32_t)});
    data.push_back(bits);
  }
  VkSpecializationInfo si{};
  si.mapEntryCount = static_cast<std::uint32_t>(entries.size());
  si.pMapEntries = entries.data();
  si.dataSize = data.size() * sizeof(std::uint32_t);
  si.pData = data.data();
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.flags = flags;
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module.get();
  ci.stage.pName = "main";
  ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &si;
  ci.layout = layout;
  VkPipeline p = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &ci, nullptr, &p), "vkCreateComputePipelines");
  return Unique<VkPipeline>(p, [device](VkPipeline x) { vkDestroyPipeline(device, x, nullptr); });
}

Unique<VkPipeline> make_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv, VkPipelineLayout layout,
                                         const SpecConstants& spec, const SpecById& extra) {
  SpecById all;
  for (std::uint32_t i = 0; i < spec.size(); ++i) all.push_back({i, spec[i]});
  all.insert(all.end(), extra.begin(), extra.end());
  return make_compute_pipeline(ctx.device(), spirv, layout, all);
}

ProgramObjects make_compute_layouts(VkDevice dev, const std::vector<ComputeBinding::Kind>& kinds, bool counting_set,
                                    std::uint32_t push_bytes) {
  ProgramObjects o;
  auto set_layout = [&](const std::vector<VkDescriptorSetLayoutBinding>& bindings) {
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = static_cast<std::uint32_t>(bindings.size());
    li.pBindings = bindings.data();
    VkDescriptorSetLayout sl = VK_NULL_HANDLE;
    check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &sl), "vkCreateDescriptorSetLayout");
    o.set_layouts.emplace_back(sl, [dev](VkDescriptorSetLayout x) { vkDestroyDescriptorSetLayout(dev, x, nullptr); });
  };
  std::vector<VkDescriptorSetLayoutBinding> lb;
  for (std::uint32_t i = 0; i < kinds.size(); ++i)
    lb.push_back({i, descriptor_type(kinds[i]), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  set_layout(lb);
  if (counting_set) set_layout({{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}});
  std::vector<VkDescriptorSetLayout> sets;
  for (const auto& l : o.set_layouts) sets.push_back(l.get());
  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = static_cast<std::uint32_t>(sets.size());
  pli.pSetLayouts = sets.data();
  pli.pushConstantRangeCount = push_bytes > 0 ? 1 : 0;
  pli.pPushConstantRanges = &range;
  VkPipelineLayout pl = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(dev, &pli, nullptr, &pl), "vkCreatePipelineLayout");
  o.layout = Unique<VkPipelineLayout>(pl, [dev](VkPipelineLayout x) { vkDestroyPipelineLayout(dev, x, nullptr); });
  return o;
}

void compute_barrier(VkCommandBuffer cmd) {
  VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  mb.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  mb.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  mb.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  mb.dstAccessMask =
      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &mb;
  vkCmdPipelineBarrier2(cmd, &di);
}

ComputeProgram::ComputeProgram(Context& ctx, std::span<const std::uint32_t> spirv,
                               const std::vector<ComputeBinding::Kind>& kinds, std::uint32_t push_bytes,
                               const SpecConstants& spec)
    : kinds_(kinds), push_bytes_(push_bytes) {
  // The layout is checked against the shader before Vulkan sees either: a binding list out of
  // the shader's order would otherwise write descriptors of one kind into another's binding.
  const auto info = reflect_spirv(spirv);
  shader_ = shader_label(spirv);
  if (!info) throw ShaderInterfaceError(shader_ + " is not SPIR-V");
  if (const auto problems = interface_problems(*info, kinds, push_bytes); !problems.empty()) {
    std::string text = shader_ + " and the pass's layout disagree:";
    for (const auto& p : problems) text += "\n    " + p;
    throw ShaderInterfaceError(text);
  }
  arrayed_.assign(kinds.size(), false);
  cube_.assign(kinds.size(), false);
  for (const auto& b : info->bindings)
    if (b.set == 0 && b.binding < kinds.size()) {
      arrayed_[b.binding] = b.arrayed;
      cube_[b.binding] = b.cube;
    }
  // While the cost model counts loop trips, programs come from their counting variants, which
  // take the counting buffer as set 1.
  Observer* observer = ctx.observer();
  std::span<const std::uint32_t> words = spirv;
  bool counting = false;
  if (observer && observer->counting())
    if (const auto variant = counting_variant(spirv); !variant.empty()) words = variant, counting = true;
  ProgramKey key{{words.begin(), words.end()}, spec, {}, push_bytes};
  for (auto k : kinds) key.kinds.push_back(static_cast<std::uint32_t>(k));
  if (counting) key.kinds.push_back(~0u);  // and a second set
  objects_ = ctx.programs().get(std::move(key), [&] {
    ProgramObjects o = make_compute_layouts(ctx.device(), kinds_, counting, push_bytes_);
    SpecById extra;
    if (counting) extra.push_back({kSpecLocalSize, info->local_size[0] * info->local_size[1] * info->local_size[2]});
    o.pipeline = make_compute_pipeline(ctx, words, o.layout.get(), spec, extra);
    return o;
  });
  if (observer) {
    ComputeRecipe r{{spirv.begin(), spirv.end()}, spec, {}, push_bytes, counting};
    for (auto k : kinds) r.kinds.push_back(static_cast<int>(k));
    observer->compute_program(pipeline(), layout(), r);
  }
}

void ComputeProgram::bind(VkCommandBuffer cmd, VkDescriptorSet set, const void* push) const {
  if (Observer* o = detail::recording_observer()) o->bound(cmd, pipeline(), set);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline());
  if (set) vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout(), 0, 1, &set, 0, nullptr);
  if (push_bytes_ > 0 && push) vkCmdPushConstants(cmd, layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push);
}

namespace {

// The most descriptor sets one pass's per-frame imports may need (rings of 3 and 2 need 12).
constexpr std::uint64_t kMaxSets = 1024;

// What writing one of a pass's sets needs besides the set: the pass's bindings and samplers, and
// which image each slot is in the set (this phase's, or one image of a per-frame import's ring).
struct SetWriter {
  const CreateContext& cc;
  const ComputeProgram& program;
  const std::vector<ComputeBinding>& bindings;
  std::string who;
  VkSampler linear, nearest;
  std::function<bool(VkFormat)> filterable;
};

// The descriptor of image binding `i` into `info`; the bytes it shows into `shown`.
void image_descriptor(const SetWriter& sw, std::uint32_t i, const SlotRef& slot, const BoundImage* img,
                      VkDescriptorImageInfo& info, std::vector<BoundBytes>& shown) {
  const auto& b = sw.bindings[i];
  if (!img) throw SlotError(sw.who + ": slot '" + slot.name + "' is not a texture");
  if (b.array && !img->array_view)
    throw SlotError(sw.who + ": slot '" + slot.name + "' has no layered view (an imported image?)");
  if (sw.program.cube(i) && !img->cube_view)
    throw ShaderInterfaceError(sw.program.shader() + ": binding " + std::to_string(i) + " ('" + slot.name +
                               "'): the shader declares a cube map, the resource bound is not one; "
                               "declare it with `cube: true`");
  if (sw.program.cube(i)) {
    // Sampled through its CUBE view; a cube's layered views serve storage writes.
  } else if (const bool layered = b.array || img->layers > 1; layered != sw.program.arrayed(i))
    throw ShaderInterfaceError(sw.program.shader() + ": binding " + std::to_string(i) + " ('" + slot.name +
                               "'): the pass binds a " + (layered ? "layered" : "2D") +
                               " view, the shader declares a " +
                               (sw.program.arrayed(i) ? "layered image (an array type)" : "2D image") +
                               (layered ? "" : "; set ComputeBinding::array"));
  if (b.kind == ComputeBinding::Kind::sampled) {
    info = {sw.filterable(img->format) ? sw.linear : sw.nearest,
            sw.program.cube(i) ? img->cube_view
            : b.array          ? img->array_view
                               : img->view,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    std::uint64_t texels = 0;
    for (std::uint32_t m = 0; m < img->mips; ++m)
      texels += std::uint64_t{std::max(1u, img->extent.width >> m)} * std::max(1u, img->extent.height >> m);
    shown.push_back({i, texels * img->layers * texel_bytes(img->fg_format)});
    return;
  }
  const auto& views = b.array ? img->array_mip_views : img->mip_views;
  if (b.mip >= views.size()) throw SlotError(sw.who + ": slot '" + slot.name + "' has no mip " + std::to_string(b.mip));
  info = {VK_NULL_HANDLE, views[b.mip], VK_IMAGE_LAYOUT_GENERAL};
  const std::uint64_t column = std::uint64_t{img->layers} * texel_bytes(img->fg_format);
  shown.push_back(
      {i, std::uint64_t{std::max(1u, img->extent.width >> b.mip)} * std::max(1u, img->extent.height >> b.mip) * column,
       column});
}

// The slot a binding shows: its own, or its fallback when it is unbound.
const SlotRef& shown_slot(const ComputeBinding& b) {
  return b.slot.bound() || !b.fallback.bound() ? b.slot : b.fallback;
}

// Writes every binding of `set`, images as `image_of` gives them, buffers of frame phase `phase`
// (a buffer the pass owns: the one of the phase's parity).
void write_set(const SetWriter& sw, VkDescriptorSet set, int phase,
               const std::function<const BoundImage*(const SlotRef&)>& image_of) {
  const auto& bindings = sw.bindings;
  std::vector<VkDescriptorImageInfo> infos(bindings.size());
  std::vector<VkDescriptorBufferInfo> binfos(bindings.size());
  std::vector<VkWriteDescriptorSet> writes;
  std::vector<BoundBytes> shown;  // for the observer: the bytes each binding's view covers
  for (std::uint32_t i = 0; i < bindings.size(); ++i) {
    const auto& b = bindings[i];
    if (b.kind != sw.program.kinds()[i])
      throw SlotError(sw.who + ": binding " + std::to_string(i) + " ('" + b.slot.name +
                      "') is of another kind than the shader's");
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = i;
    w.descriptorCount = 1;
    w.descriptorType = descriptor_type(b.kind);
    if (const VkBuffer owned = b.owned[static_cast<std::size_t>(phase & 1)]) {
      binfos[i] = {owned, 0, VK_WHOLE_SIZE};
      w.pBufferInfo = &binfos[i];
      writes.push_back(w);
      continue;
    }
    if (b.kind == ComputeBinding::Kind::uniform_buffer)
      throw SlotError(sw.who + ": binding " + std::to_string(i) + " is a uniform buffer without a buffer");
    const SlotRef& slot = shown_slot(b);
    if (!slot.bound())
      throw SlotError(sw.who + " binds slot '" + b.slot.name + "' to its shader, but nothing is bound to it");
    if (b.kind == ComputeBinding::Kind::storage_buffer) {
      const BoundBuffer* buf = sw.cc.res.buffer(slot, phase);
      if (!buf) throw SlotError(sw.who + ": slot '" + slot.name + "' is not a buffer");
      binfos[i] = {buf->buffer, 0, VK_WHOLE_SIZE};
      w.pBufferInfo = &binfos[i];
      shown.push_back({i, buf->size});
    } else {
      image_descriptor(sw, i, slot, image_of(slot), infos[i], shown);
      w.pImageInfo = &infos[i];
    }
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(sw.cc.ctx.device(), static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
  if (Observer* o = sw.cc.ctx.observer()) o->descriptor_set(set, std::move(shown));
}

}  // namespace

ComputeSets::ComputeSets(const CreateContext& cc, const ComputeProgram& program,
                         const std::vector<ComputeBinding>& bindings)
    : res_(&cc.res) {
  Context& ctx = cc.ctx;
  VkDevice dev = ctx.device();
  const std::string who = "pass '" + cc.pass.name + "' (" + cc.type.name + ")";
  if (bindings.size() != program.kinds().size())
    throw SlotError(who + " binds " + std::to_string(bindings.size()) + " resources to a shader with " +
                    std::to_string(program.kinds().size()) + " bindings");
  if (bindings.empty()) return;
  linear_ = make_sampler(ctx, VK_FILTER_LINEAR);
  // Formats that cannot be filtered (depth on most devices, integers) get a nearest sampler.
  nearest_ = make_sampler(ctx, VK_FILTER_NEAREST);
  auto filterable = [&](VkFormat f) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physical(), f, &fp);
    return (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
  };
  // The per-frame imports bound (each once, however many bindings show it): a set for every
  // combination of their ring images, on each phase.
  for (const auto& b : bindings) {
    const SlotRef& slot = shown_slot(b);
    if (b.kind == ComputeBinding::Kind::storage_buffer || b.kind == ComputeBinding::Kind::uniform_buffer ||
        !slot.bound() || cc.res.ring_size(slot) < 2)
      continue;
    bool seen = false;
    for (const auto& r : rings_) seen = seen || r.physical == slot.physical;
    if (!seen) rings_.push_back(slot), sizes_.push_back(cc.res.ring_size(slot));
  }
  phases_ = static_cast<std::uint32_t>(std::max(1, cc.res.phases()));
  std::uint64_t count = phases_;
  for (std::uint32_t n : sizes_) count = std::min<std::uint64_t>(count * n, kMaxSets + 1);
  if (count > kMaxSets)
    throw PassCreateError(who + " binds per-frame imports whose rings need more than " + std::to_string(kMaxSets) +
                              " descriptor sets (one per combination of their images, per frame phase)",
                          "give the pass fewer per-frame imports, or rings of fewer images");
  std::vector<VkDescriptorPoolSize> sizes;
  for (const auto& b : bindings) sizes.push_back({descriptor_type(b.kind), static_cast<std::uint32_t>(count)});
  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = static_cast<std::uint32_t>(count);
  pi.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  pi.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(dev, &pi, nullptr, &pool), "vkCreateDescriptorPool");
  pool_ = Unique<VkDescriptorPool>(pool, [dev](VkDescriptorPool x) { vkDestroyDescriptorPool(dev, x, nullptr); });
  const SetWriter sw{cc, program, bindings, who, linear_.get(), nearest_.get(), filterable};
  const VkDescriptorSetLayout sl = program.set_layout();
  sets_.assign(count, VK_NULL_HANDLE);
  for (std::uint32_t s = 0; s < count; ++s) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &sl;
    check(vkAllocateDescriptorSets(dev, &ai, &sets_[s]), "vkAllocateDescriptorSets");
    const int phase = static_cast<int>(s % phases_);
    std::vector<std::uint32_t> position(rings_.size());
    for (std::uint32_t k = 0, rest = s / phases_; k < rings_.size(); rest /= sizes_[k], ++k)
      position[k] = rest % sizes_[k];
    write_set(sw, sets_[s], phase, [&](const SlotRef& slot) -> const BoundImage* {
      for (std::size_t k = 0; k < rings_.size(); ++k)
        if (rings_[k].physical == slot.physical) return cc.res.ring_image(slot, position[k]);
      return cc.res.image(slot, phase);
    });
  }
}

VkDescriptorSet ComputeSets::get(int phase) const {
  if (sets_.empty()) return VK_NULL_HANDLE;
  std::size_t v = 0;
  for (std::size_t k = rings_.size(); k-- > 0;) v = v * sizes_[k] + res_->ring_position(rings_[k]);
  return sets_[phases_ * v + static_cast<std::size_t>(phase) % phases_];
}

namespace {

std::vector<ComputeBinding::Kind> kinds_of(const std::vector<ComputeBinding>& bindings) {
  std::vector<ComputeBinding::Kind> k;
  for (const auto& b : bindings) k.push_back(b.kind);
  return k;
}

}  // namespace

ComputePass::ComputePass(CreateContext& cc, std::span<const std::uint32_t> spirv, std::vector<ComputeBinding> bindings,
                         std::uint32_t push_bytes, SlotRef extent, std::uint32_t extent_mip, const SpecConstants& spec)
    : program_(cc.ctx, spirv, kinds_of(bindings), push_bytes, spec),
      sets_(cc, program_, bindings),
      group_(local_size(spirv)) {
  cc.image(extent);  // bound, and a texture
  extent_slot_ = extent;
  extent_mip_ = extent_mip;
}

Extent2D ComputePass::dispatch_extent(const RecordContext& rc) const {
  const Extent2D e = rc.extent(extent_slot_);
  return {std::max(1u, e.width >> extent_mip_), std::max(1u, e.height >> extent_mip_)};
}

void ComputePass::fill_push(RecordContext&, std::vector<std::uint8_t>&) {}

void ComputePass::record(RecordContext& rc) {
  std::vector<std::uint8_t> push(program_.push_bytes(), 0);
  if (!push.empty()) fill_push(rc, push);
  program_.bind(rc.cmd, sets_.get(rc.frame.phase), push.data());
  dispatch_groups(rc.cmd, dispatch_extent(rc), group_);
}

}  // namespace fg::vk
