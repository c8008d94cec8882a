/* Plugins whose strings and counts the host must not trust (tests/vulkan/test_plugins.cpp), one
 * per FG_HOSTILE_VARIANT:
 * 1: docs holding ANSI escapes, control characters, a line break and bytes that are not UTF-8.
 *    It loads; `fg passes` shows those bytes escaped.
 * 2: a slot name holding an ANSI escape: refused, the name quoted safely in the message.
 * 3: an enum param whose sweep_count (100) is more than the 64 a quality knob may, over an array
 *    of 2: refused, naming the param, and the array is not read past its end.
 * Its passes are never created: `fg passes` and the loading checks are what the tests look at. */
#include <stdio.h>

#include "framegraph/plugin/fg_plugin.h"
#include "never_created.h"

#ifndef FG_HOSTILE_VARIANT
#define FG_HOSTILE_VARIANT 1
#endif


static const char* const kIn[] = {"rgba16f"};
static const char* const kOut[] = {"rgba8"};
static const FgSlotDecl kSlots[] = {
#if FG_HOSTILE_VARIANT == 2
    {"col\x1b[2Jor", 0, FG_ACCESS_SAMPLED, kIn, 1, NULL, 0, 0, "input"},
#else
    {"color", 0, FG_ACCESS_SAMPLED, kIn, 1, NULL, 0, 0, "line one\nfg: error: a line the plugin forged"},
#endif
    {"out", 1, FG_ACCESS_STORAGE_WRITE, kOut, 1, "rgba8", 0, 0, "output"},
};

static const char* const kModes[] = {"fast", "fine"};
static const double kSweep[] = {0, 1};
static const FgParamDecl kParams[] = {
    {"mode", FG_PARAM_ENUM, 0, "fast", 0, 0, 0, kModes, 2, "\x1b]0;pwned\x07 sets the terminal's title", kSweep,
#if FG_HOSTILE_VARIANT == 3
     100
#else
     2
#endif
    },
};

static const FgPassTypeDecl kTypes[] = {{"test.hostile", "hostile",
                                         "Red \x1b[31mALERT\x1b[0m, a bell \x07, and bytes \xff\xfe that are not UTF-8",
                                         kSlots, 2, kParams, 1, create, record, destroy}};

FG_PLUGIN_EXPORT int fg_plugin_entry(uint32_t host_abi_version, FgPluginTable* table, char* reason,
                                     size_t reason_size) {
  (void)host_abi_version;
  (void)reason;
  (void)reason_size;
  table->abi_version = FG_PLUGIN_ABI_VERSION;
  table->name = "hostile";
  table->types = kTypes;
  table->type_count = 1;
  return 1;
}
