/* An example pass plugin, in plain C: `example.tonemap_reinhard`, a second tone-mapping operator
 * (extended Reinhard with a white point) with the same slots as the built-in `tonemap`, so a graph
 * swaps one for the other by changing the pass's `type`.
 *
 * It gets every Vulkan function through the host's vkGetDeviceProcAddr, builds one compute
 * pipeline from the SPIR-V compiled into it (tonemap_reinhard.comp), and keeps a descriptor set
 * per pair of image views it has been recorded with.
 *
 * The build defines FG_EXAMPLE_VARIANT to make the broken plugins the host's tests feed it:
 * 1 is built for a newer ABI and refuses the host, 5 answers as built for an older one, 2 declares
 * a malformed schema, 3 refuses every create, 4 declares a type name the host already has, 6 gives
 * a role a slot the type lacks. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "framegraph/plugin/fg_plugin.h"
#include "tonemap_reinhard_spirv.h" /* tonemap_reinhard_spirv[], from glslangValidator --vn */

#ifndef FG_EXAMPLE_VARIANT
#define FG_EXAMPLE_VARIANT 0
#endif

#define MAX_SETS 8

typedef struct Pass {
  VkDevice device;
  PFN_vkDestroyPipeline destroy_pipeline;
  PFN_vkDestroyPipelineLayout destroy_pipeline_layout;
  PFN_vkDestroyDescriptorSetLayout destroy_set_layout;
  PFN_vkDestroyDescriptorPool destroy_pool;
  PFN_vkDestroySampler destroy_sampler;
  PFN_vkAllocateDescriptorSets allocate_sets;
  PFN_vkUpdateDescriptorSets update_sets;
  PFN_vkCmdBindPipeline cmd_bind_pipeline;
  PFN_vkCmdBindDescriptorSets cmd_bind_sets;
  PFN_vkCmdPushConstants cmd_push_constants;
  PFN_vkCmdDispatch cmd_dispatch;
  VkSampler sampler;
  VkDescriptorSetLayout set_layout;
  VkPipelineLayout pipeline_layout;
  VkPipeline pipeline;
  VkDescriptorPool pool;
  struct {
    VkImageView src, dst;
    VkDescriptorSet set;
  } sets[MAX_SETS];
  int set_count;
  struct {
    float exposure_scale;
    float inv_white_sq;
    int luminance;
  } push;
} Pass;

/* Declaration order: the host passes images and params in this order. */
enum { SLOT_IN = 0, SLOT_OUT = 1 };
enum { PARAM_EXPOSURE = 0, PARAM_WHITE = 1, PARAM_CURVE = 2 };

static const char* const kHdrFormats[] = {"rgba16f", "rgba32f", "r11g11b10f"};
#if FG_EXAMPLE_VARIANT == 2
static const char* const kOutFormats[] = {"rgba8", "rgba16ff"}; /* malformed: no such format */
#else
static const char* const kOutFormats[] = {"rgba8", "rgba16f"};
#endif
static const char* const kCurves[] = {"per_channel", "luminance"};

static const FgSlotDecl kSlots[] = {
    {"color", 0, FG_ACCESS_SAMPLED, kHdrFormats, 3, NULL, 0, 0, "HDR colour, linear"},
    {"color", 1, FG_ACCESS_STORAGE_WRITE, kOutFormats, 2, "rgba8", 0, 0, "display colour, sRGB-encoded by the shader"},
};

static const FgParamDecl kParams[] = {
    {"exposure", FG_PARAM_FLOAT, 0.0, NULL, 1, -16.0, 16.0, NULL, 0, "exposure adjustment in EV stops", NULL, 0},
    {"white", FG_PARAM_FLOAT, 4.0, NULL, 1, 1.0, 64.0, NULL, 0,
     "the linear value (after exposure) that maps to white", NULL, 0},
    {"curve", FG_PARAM_ENUM, 0.0, "per_channel", 0, 0.0, 0.0, kCurves, 2,
     "apply the curve to each channel, or to the luminance keeping the chroma", NULL, 0},
};

static void fail(char* error, size_t size, const char* what) { snprintf(error, size, "%s", what); }

static void destroy(void* instance) {
  Pass* p = (Pass*)instance;
  if (!p) return;
  if (p->pipeline) p->destroy_pipeline(p->device, p->pipeline, NULL);
  if (p->pipeline_layout) p->destroy_pipeline_layout(p->device, p->pipeline_layout, NULL);
  if (p->pool) p->destroy_pool(p->device, p->pool, NULL);
  if (p->set_layout) p->destroy_set_layout(p->device, p->set_layout, NULL);
  if (p->sampler) p->destroy_sampler(p->device, p->sampler, NULL);
  free(p);
}

static void* create(const FgCreateInfo* info, char* error, size_t error_size) {
#if FG_EXAMPLE_VARIANT == 3
  (void)info;
  fail(error, error_size, "this build of the plugin refuses every pass (a test of the host's error path)");
  return NULL;
#else
  if (info->image_count != 2 || info->param_count != 3) {
    fail(error, error_size, "the host bound an unexpected number of slots or params");
    return NULL;
  }
  const FgImage* in = &info->images[SLOT_IN];
  const FgImage* out = &info->images[SLOT_OUT];
  if (!in->bound || !out->bound) {
    fail(error, error_size, "both slots must be bound");
    return NULL;
  }
  if (in->width != out->width || in->height != out->height) {
    fail(error, error_size, "the input and the output must have the same size");
    return NULL;
  }
  Pass* p = (Pass*)calloc(1, sizeof(Pass));
  if (!p) {
    fail(error, error_size, "out of memory");
    return NULL;
  }
  VkDevice dev = info->device;
  p->device = dev;
#define LOAD(var, fn)                                                    \
  do {                                                                   \
    (var) = (PFN_##fn)info->get_device_proc_addr(dev, #fn);             \
    if (!(var)) {                                                        \
      fail(error, error_size, "the device has no " #fn);                \
      destroy(p);                                                        \
      return NULL;                                                       \
    }                                                                    \
  } while (0)
  PFN_vkCreateShaderModule create_module;
  PFN_vkDestroyShaderModule destroy_module;
  PFN_vkCreateSampler create_sampler;
  PFN_vkCreateDescriptorSetLayout create_set_layout;
  PFN_vkCreatePipelineLayout create_pipeline_layout;
  PFN_vkCreateComputePipelines create_pipelines;
  PFN_vkCreateDescriptorPool create_pool;
  LOAD(create_module, vkCreateShaderModule);
  LOAD(destroy_module, vkDestroyShaderModule);
  LOAD(create_sampler, vkCreateSampler);
  LOAD(create_set_layout, vkCreateDescriptorSetLayout);
  LOAD(create_pipeline_layout, vkCreatePipelineLayout);
  LOAD(create_pipelines, vkCreateComputePipelines);
  LOAD(create_pool, vkCreateDescriptorPool);
  LOAD(p->destroy_pipeline, vkDestroyPipeline);
  LOAD(p->destroy_pipeline_layout, vkDestroyPipelineLayout);
  LOAD(p->destroy_set_layout, vkDestroyDescriptorSetLayout);
  LOAD(p->destroy_pool, vkDestroyDescriptorPool);
  LOAD(p->destroy_sampler, vkDestroySampler);
  LOAD(p->allocate_sets, vkAllocateDescriptorSets);
  LOAD(p->update_sets, vkUpdateDescriptorSets);
  LOAD(p->cmd_bind_pipeline, vkCmdBindPipeline);
  LOAD(p->cmd_bind_sets, vkCmdBindDescriptorSets);
  LOAD(p->cmd_push_constants, vkCmdPushConstants);
  LOAD(p->cmd_dispatch, vkCmdDispatch);
#undef LOAD

  const double white = info->params[PARAM_WHITE].number;
  p->push.exposure_scale = (float)pow(2.0, info->params[PARAM_EXPOSURE].number);
  p->push.inv_white_sq = (float)(1.0 / (white * white));
  p->push.luminance = strcmp(info->params[PARAM_CURVE].choice, "luminance") == 0;

  VkSamplerCreateInfo si = {VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkDescriptorSetLayoutBinding b[2] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, NULL},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, NULL},
  };
  VkDescriptorSetLayoutCreateInfo li = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = 2;
  li.pBindings = b;
  VkPushConstantRange range = {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(p->push)};
  VkPipelineLayoutCreateInfo pli = {VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, MAX_SETS},
                                   {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, MAX_SETS}};
  VkDescriptorPoolCreateInfo poi = {VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poi.maxSets = MAX_SETS;
  poi.poolSizeCount = 2;
  poi.pPoolSizes = sizes;
  VkShaderModuleCreateInfo mi = {VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  mi.codeSize = sizeof(tonemap_reinhard_spirv);
  mi.pCode = tonemap_reinhard_spirv;
  VkShaderModule module = VK_NULL_HANDLE;
  if (create_sampler(dev, &si, NULL, &p->sampler) != VK_SUCCESS ||
      create_set_layout(dev, &li, NULL, &p->set_layout) != VK_SUCCESS) {
    fail(error, error_size, "cannot create the sampler or the descriptor set layout");
    destroy(p);
    return NULL;
  }
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &p->set_layout;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &range;
  if (create_pipeline_layout(dev, &pli, NULL, &p->pipeline_layout) != VK_SUCCESS ||
      create_pool(dev, &poi, NULL, &p->pool) != VK_SUCCESS || create_module(dev, &mi, NULL, &module) != VK_SUCCESS) {
    fail(error, error_size, "cannot create the pipeline layout, the descriptor pool or the shader module");
    destroy(p);
    return NULL;
  }
  VkComputePipelineCreateInfo ci = {VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module;
  ci.stage.pName = "main";
  ci.layout = p->pipeline_layout;
  const VkResult r = create_pipelines(dev, VK_NULL_HANDLE, 1, &ci, NULL, &p->pipeline);
  destroy_module(dev, module, NULL);
  if (r != VK_SUCCESS) {
    fail(error, error_size, "cannot create the compute pipeline");
    destroy(p);
    return NULL;
  }
  return p;
#endif
}

/* The descriptor set for this pair of views: found, or written once into a fresh set. */
static VkDescriptorSet set_for(Pass* p, const FgImage* in, const FgImage* out) {
  for (int i = 0; i < p->set_count; ++i)
    if (p->sets[i].src == in->view && p->sets[i].dst == out->view) return p->sets[i].set;
  if (p->set_count == MAX_SETS) return VK_NULL_HANDLE;
  VkDescriptorSetAllocateInfo ai = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = p->pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &p->set_layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  if (p->allocate_sets(p->device, &ai, &set) != VK_SUCCESS) return VK_NULL_HANDLE;
  VkDescriptorImageInfo src = {p->sampler, in->view, in->layout};
  VkDescriptorImageInfo dst = {VK_NULL_HANDLE, out->view, out->layout};
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  w[0].dstSet = set;
  w[0].dstBinding = 0;
  w[0].descriptorCount = 1;
  w[0].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  w[0].pImageInfo = &src;
  w[1].dstSet = set;
  w[1].dstBinding = 1;
  w[1].descriptorCount = 1;
  w[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  w[1].pImageInfo = &dst;
  p->update_sets(p->device, 2, w, 0, NULL);
  p->sets[p->set_count].src = in->view;
  p->sets[p->set_count].dst = out->view;
  p->sets[p->set_count].set = set;
  ++p->set_count;
  return set;
}

static void record(void* instance, const FgRecordInfo* info) {
  Pass* p = (Pass*)instance;
  const FgImage* in = &info->images[SLOT_IN];
  const FgImage* out = &info->images[SLOT_OUT];
  VkDescriptorSet set = set_for(p, in, out);
  if (set == VK_NULL_HANDLE) {
    fprintf(stderr, "example.tonemap_reinhard: more than %d distinct image views; the frame is not tone mapped\n",
            MAX_SETS);
    return;
  }
  p->cmd_bind_pipeline(info->cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->pipeline);
  p->cmd_bind_sets(info->cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->pipeline_layout, 0, 1, &set, 0, NULL);
  p->cmd_push_constants(info->cmd, p->pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(p->push), &p->push);
  p->cmd_dispatch(info->cmd, (out->width + 7) / 8, (out->height + 7) / 8, 1);
}

static const FgPassTypeDecl kTypes[] = {{
#if FG_EXAMPLE_VARIANT == 4
    "tonemap", /* taken by the built-in */
#else
    "example.tonemap_reinhard",
#endif
    "tonemap",
    "Extended Reinhard tone mapping with a white point, from HDR to 8-bit sRGB (an example plugin)",
    kSlots, 2, kParams, 3, create, record, destroy}};

/* What the type is to the ground truths and fg bench: the image a viewer sees (its output).
 * Variant 6 names a slot the type lacks. */
FG_PLUGIN_EXPORT int fg_plugin_roles(const char* type_name, FgPassRoles* roles) {
  if (strcmp(type_name, kTypes[0].name) != 0) return 0;
#if FG_EXAMPLE_VARIANT == 6
  roles->display = "colour";
#else
  roles->display = "color";
#endif
  return 1;
}

FG_PLUGIN_EXPORT int fg_plugin_entry(uint32_t host_abi_version, FgPluginTable* table, char* reason, size_t reason_size) {
#if FG_EXAMPLE_VARIANT == 1
  const uint32_t built_for = FG_PLUGIN_ABI_VERSION + 1; /* as if built against a newer header */
#elif FG_EXAMPLE_VARIANT == 5
  const uint32_t built_for = FG_PLUGIN_ABI_VERSION - 1; /* as if built against an older header */
#else
  const uint32_t built_for = FG_PLUGIN_ABI_VERSION;
#endif
  if (host_abi_version < built_for) {
    snprintf(reason, reason_size, "built for plugin ABI version %u, the host offers %u", (unsigned)built_for,
             (unsigned)host_abi_version);
    return 0;
  }
  table->abi_version = built_for;
  table->name = "example tone mappers";
  table->types = kTypes;
  table->type_count = 1;
  return 1;
}
