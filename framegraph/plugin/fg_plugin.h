/* framegraph pass plugins: the C interface between a host (the `fg` tool, or an engine linking
 * framegraph) and a shared library that adds pass types.
 *
 * Plain C, no C++ types across the boundary. A plugin exports one function, FG_PLUGIN_ENTRY
 * (`fg_plugin_entry`). The host calls it with the ABI version it speaks; the plugin either fills
 * the table with its pass types and returns 1, or returns 0 with a reason (for instance "built for
 * ABI 2, the host offers 1"). The host then checks the version the table states, and every
 * declared schema exactly as it checks its built-in types: a malformed schema or a type name that
 * is taken refuses the plugin, naming the file.
 *
 * Everything the table points to (names, slot and param arrays, strings) must stay valid while
 * the library is loaded: static storage is the usual choice. The host never frees it.
 *
 * A pass type's functions:
 * - create: once per pass of a graph being built on a device. It gets the device, the images
 *   bound to its slots (formats and extents; the views are one frame's, not every frame's) and its
 *   params, and builds its pipelines from the SPIR-V it ships. It returns an instance pointer, or
 *   NULL with a message in `error` (the host reports it, naming the pass and the plugin, and the
 *   graph does not build).
 * - record: every frame, into the host's command buffer, between the host's barriers. Inputs are
 *   in VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL (sampled) or VK_IMAGE_LAYOUT_GENERAL (storage),
 *   outputs in VK_IMAGE_LAYOUT_GENERAL (storage writes), as `layout` says. The views of history
 *   resources alternate between two images from frame to frame, and those of an engine's
 *   per-frame imports are this frame's image of the engine's ring (the graph copies nothing into
 *   an image of its own): a plugin that caches descriptor sets keys them by view, and may meet as
 *   many views a slot as the ring has images, times two for history. It must not submit, wait, or record barriers for other passes'
 *   resources.
 * - destroy: when the graph goes (the device is idle then).
 */
#ifndef FG_PLUGIN_H
#define FG_PLUGIN_H

#include <stddef.h>
#include <stdint.h>
#include <vulkan/vulkan.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this header. A host and a plugin work together only when they agree on it. */
#define FG_PLUGIN_ABI_VERSION 1u

#if defined(_WIN32)
#define FG_PLUGIN_EXPORT __declspec(dllexport)
#else
#define FG_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* How a slot touches its image. */
typedef enum FgAccess {
  FG_ACCESS_SAMPLED = 0,       /* input: read through a sampler (SHADER_READ_ONLY_OPTIMAL) */
  FG_ACCESS_STORAGE_READ = 1,  /* input: imageLoad (GENERAL) */
  FG_ACCESS_STORAGE_WRITE = 2  /* output: imageStore (GENERAL) */
} FgAccess;

typedef enum FgParamType {
  FG_PARAM_BOOL = 0,
  FG_PARAM_INT = 1,
  FG_PARAM_FLOAT = 2,
  FG_PARAM_ENUM = 3
} FgParamType;

/* One input or output of a pass type. Formats are the host's format names: "rgba8",
 * "rgba8_srgb", "bgra8", "bgra8_srgb", "rgba16f", "rgba32f", "rg16f", "rg32f", "r16f", "r32f",
 * "d32f". */
typedef struct FgSlotDecl {
  const char* name;
  int is_output;                /* 0: input, 1: output */
  FgAccess access;
  const char* const* formats;   /* accepted formats; format_count 0: any */
  uint32_t format_count;
  const char* default_format;   /* outputs: what an undeclared resource bound here is created as */
  int history;                  /* inputs: bound to last frame's value (`name@prev`) */
  int optional;                 /* inputs: may be left unbound */
  const char* doc;
} FgSlotDecl;

/* One typed param. Numbers (bool: 0 or 1) in default_number; enums name their default among
 * `choices`. A quality knob lists the values a speed/accuracy sweep tries (`fg bench`, `fg tune`). */
typedef struct FgParamDecl {
  const char* name;
  FgParamType type;
  double default_number;
  const char* default_choice;
  int has_range;  /* int, float: min and max hold */
  double min, max;
  const char* const* choices; /* enum */
  uint32_t choice_count;
  const char* doc;            /* one line, with units */
  const double* sweep;        /* numbers (bool 0/1; enum: indices into choices); NULL: not a knob */
  uint32_t sweep_count;
} FgParamDecl;

/* A param's value as the host bound it (the graph's value or the default). */
typedef struct FgParamValue {
  const char* name;
  FgParamType type;
  double number;       /* bool, int, float */
  const char* choice;  /* enum */
} FgParamValue;

/* An image bound to a slot, as this frame sees it. */
typedef struct FgImage {
  const char* slot;
  int is_output;
  int bound;           /* 0: an optional input left unbound (the rest is zero) */
  VkImage image;
  VkImageView view;    /* every mip, 2D */
  VkFormat format;
  uint32_t width, height;
  VkImageLayout layout;
  int history_valid;   /* history inputs: whether last frame's contents are valid this frame */
} FgImage;

typedef struct FgCreateInfo {
  uint32_t abi_version;
  VkInstance instance;
  VkPhysicalDevice physical_device;
  VkDevice device;
  PFN_vkGetInstanceProcAddr get_instance_proc_addr;
  PFN_vkGetDeviceProcAddr get_device_proc_addr;
  const char* pass_name;
  const FgImage* images; /* one per declared slot, in declaration order */
  uint32_t image_count;
  const FgParamValue* params; /* one per declared param, in declaration order */
  uint32_t param_count;
} FgCreateInfo;

/* One frame's camera and the conventions of its G-buffer: fg::View (framegraph/core/view.hpp)
 * in plain C, the same fields in the same order. Matrices are column-major (element [c * 4 + r]
 * is column c, row r). `struct_size` is sizeof(FgView) as the host that filled it knows it:
 * fields added later go at the end, and a plugin reads only those within struct_size. */
typedef enum FgDepthDirection { FG_DEPTH_REVERSE = 0, FG_DEPTH_FORWARD = 1 } FgDepthDirection;
typedef enum FgDepthRange { FG_DEPTH_ZERO_TO_ONE = 0, FG_DEPTH_MINUS_ONE_TO_ONE = 1 } FgDepthRange;
typedef enum FgMotionUnits { FG_MOTION_PIXELS = 0, FG_MOTION_UV = 1 } FgMotionUnits;
typedef enum FgMotionDirection {
  FG_MOTION_CURRENT_TO_PREVIOUS = 0,
  FG_MOTION_PREVIOUS_TO_CURRENT = 1
} FgMotionDirection;

typedef struct FgView {
  uint32_t struct_size;
  float view[16], proj[16];           /* this frame: world to view, view to clip (unjittered) */
  float prev_view[16], prev_proj[16]; /* last frame's */
  float jitter_px[2], prev_jitter_px[2]; /* pixels, x right, y down */
  float eye[3], prev_eye[3];          /* world space, metres */
  float near_plane, far_plane;        /* metres; far may be +infinity */
  uint32_t width, height;             /* the image the jitter and pixel motion are measured on */
  FgDepthDirection depth_direction;
  FgDepthRange depth_range;
  FgMotionUnits motion_units;
  FgMotionDirection motion_direction;
  float motion_scale[2]; /* the vector in motion_units and motion_direction is scale * stored */
} FgView;

typedef struct FgRecordInfo {
  VkCommandBuffer cmd;
  uint64_t frame_index;
  const FgImage* images; /* as in FgCreateInfo, this frame's views */
  uint32_t image_count;
  const FgParamValue* params;
  uint32_t param_count;
  /* This frame's camera, or NULL when the graph has none. Added after the fields above: a plugin
   * built against a header without it never reads it. */
  const FgView* view;
} FgRecordInfo;

typedef struct FgPassTypeDecl {
  const char* name;    /* registry key, for example "example.aces": letters, digits, '.', '_' */
  const char* family;  /* swappable group, for example "tonemap" */
  const char* doc;
  const FgSlotDecl* slots;
  uint32_t slot_count;
  const FgParamDecl* params;
  uint32_t param_count;
  void* (*create)(const FgCreateInfo* info, char* error, size_t error_size);
  void (*record)(void* instance, const FgRecordInfo* info);
  void (*destroy)(void* instance);
} FgPassTypeDecl;

typedef struct FgPluginTable {
  uint32_t abi_version;  /* the version the plugin was built for: FG_PLUGIN_ABI_VERSION */
  const char* name;      /* for messages */
  const FgPassTypeDecl* types;
  uint32_t type_count;
} FgPluginTable;

/* The roles a type plays for the ground truths and `fg bench` (PassRoles in
 * framegraph/registry/pass_type.hpp), by the type's own slot and param names; NULL or "": not
 * that role. Optional: a plugin that exports `fg_plugin_roles` is asked once for each of its
 * types after its table is read, and returns 1 with `roles` filled (the host zeroes it first) or
 * 0 when the type plays none. The strings must outlive the plugin's loading. */
typedef struct FgPassRoles {
  const char* scene_color;   /* output: the scene's lit colour, what the references render */
  const char* scene_depth;   /* output: the scene's depth */
  const char* scene_normal;  /* output: the scene's normals */
  const char* display;       /* output: the display-referred image a viewer shows */
  const char* estimate_from; /* an estimator a reference replaces: its input forwarded ... */
  const char* estimate_to;   /* ... to whatever read this output */
  int temporal;              /* 1: accumulates over frames */
  const char* reflection;        /* the reflection composite: its reflection input, */
  const char* reflection_normal; /* the normals input its fade reads, */
  const char* reflection_fade;   /* and the vec2 param of that fade */
  /* A lens (depth of field), which the lens reference renders through: the float params that
   * hold it. focus distance and f-number make the role; NULL or "" for one of the others takes
   * the value after it. Added after the fields above: a plugin built against a header without
   * them leaves them zero, and declares no lens. */
  const char* lens_focus_distance; /* metres */
  const char* lens_f_number;
  const char* lens_focal_length; /* millimetres; NULL: 50 */
  const char* lens_sensor_width; /* millimetres; NULL: 36 */
  const char* lens_max_coc;      /* the largest circle of confusion, pixels; NULL: 16 */
} FgPassRoles;

#define FG_PLUGIN_ROLES_NAME "fg_plugin_roles"
typedef int (*FgPluginRoles)(const char* type_name, FgPassRoles* roles);

/* The entry point's name and type. Returns 1 with `table` filled, or 0 with a reason. */
#define FG_PLUGIN_ENTRY_NAME "fg_plugin_entry"
typedef int (*FgPluginEntry)(uint32_t host_abi_version, FgPluginTable* table, char* reason, size_t reason_size);

#ifdef __cplusplus
}
#endif

#endif /* FG_PLUGIN_H */
