/* A plugin type that declares a lens through fg_plugin_roles (tests/vulkan/test_plugins.cpp),
 * one per FG_LENS_VARIANT:
 * 1: the lens from four of its float params (the sensor width left at its default). It loads,
 *    and the host reads the lens from the pass's params.
 * 2: the f-number named after an int param: refused, naming the field and the param.
 * 3: a focal length but neither focus distance nor f-number: refused.
 * Its passes are never created: the loading checks and the role are what the tests look at. */
#include <stdio.h>
#include <string.h>

#include "framegraph/plugin/fg_plugin.h"
#include "never_created.h"

#ifndef FG_LENS_VARIANT
#define FG_LENS_VARIANT 1
#endif


static const char* const kColor[] = {"rgba16f"};
static const char* const kDepth[] = {"d32f"};
static const FgSlotDecl kSlots[] = {
    {"color", 0, FG_ACCESS_SAMPLED, kColor, 1, NULL, 0, 0, "the sharp image"},
    {"depth", 0, FG_ACCESS_SAMPLED, kDepth, 1, NULL, 0, 0, "the scene's depth"},
    {"out", 1, FG_ACCESS_STORAGE_WRITE, kColor, 1, "rgba16f", 0, 0, "the blurred image"},
};

static const FgParamDecl kParams[] = {
    {"focus_m", FG_PARAM_FLOAT, 3.5, NULL, 1, 0.1, 1000.0, NULL, 0, "focus distance, metres", NULL, 0},
    {"aperture", FG_PARAM_FLOAT, 2.0, NULL, 1, 0.5, 64.0, NULL, 0, "f-number", NULL, 0},
    {"focal_mm", FG_PARAM_FLOAT, 35.0, NULL, 1, 1.0, 1000.0, NULL, 0, "focal length, millimetres", NULL, 0},
    {"coc_limit", FG_PARAM_FLOAT, 24.0, NULL, 1, 1.0, 256.0, NULL, 0, "largest circle of confusion, pixels", NULL, 0},
    {"rings", FG_PARAM_INT, 3, NULL, 1, 1, 8, NULL, 0, "gather rings", NULL, 0},
};

static const FgPassTypeDecl kTypes[] = {
    {"test.lens_blur", "lens_blur", "A depth-of-field type that declares its lens", kSlots, 3, kParams, 5, create,
     record, destroy}};

FG_PLUGIN_EXPORT int fg_plugin_roles(const char* type_name, FgPassRoles* roles) {
  if (strcmp(type_name, kTypes[0].name) != 0) return 0;
  roles->estimate_from = "color";
  roles->estimate_to = "out";
#if FG_LENS_VARIANT == 3
  roles->lens_focal_length = "focal_mm";
#else
  roles->lens_focus_distance = "focus_m";
#if FG_LENS_VARIANT == 2
  roles->lens_f_number = "rings";
#else
  roles->lens_f_number = "aperture";
#endif
  roles->lens_focal_length = "focal_mm";
  roles->lens_max_coc = "coc_limit";
#endif
  return 1;
}

FG_PLUGIN_EXPORT int fg_plugin_entry(uint32_t host_abi_version, FgPluginTable* table, char* reason,
                                     size_t reason_size) {
  (void)host_abi_version;
  (void)reason;
  (void)reason_size;
  table->abi_version = FG_PLUGIN_ABI_VERSION;
  table->name = "lens";
  table->types = kTypes;
  table->type_count = 1;
  return 1;
}
