/* A plugin type that keeps the view its record is handed (FgRecordInfo::view), for
 * tests/vulkan/test_view.cpp to read back through fg_test_view_probe_last. It records nothing. */
#include <string.h>

#include "framegraph/plugin/fg_plugin.h"

static int instance_;
static FgView last_;
static int seen_;

static void* create(const FgCreateInfo* info, char* error, size_t error_size) {
  (void)info;
  (void)error;
  (void)error_size;
  return &instance_;
}
static void record(void* instance, const FgRecordInfo* info) {
  (void)instance;
  seen_ = info->view != NULL && info->view->struct_size >= sizeof(FgView);
  if (seen_) memcpy(&last_, info->view, sizeof(FgView));
}
static void destroy(void* instance) { (void)instance; }

static const char* const kFormats[] = {"r32f"};
static const FgSlotDecl kSlots[] = {{"out", 1, FG_ACCESS_STORAGE_WRITE, kFormats, 1, "r32f", 0, 0, "left as it is"}};
static const FgPassTypeDecl kTypes[] = {
    {"test.view_probe", "view_probe", "Keeps the view it is recorded with", kSlots, 1, NULL, 0, create, record,
     destroy}};

/* 1 with the view the last record got, 0 when it got none. */
FG_PLUGIN_EXPORT int fg_test_view_probe_last(FgView* out) {
  if (seen_) *out = last_;
  return seen_;
}

FG_PLUGIN_EXPORT int fg_plugin_entry(uint32_t host_abi_version, FgPluginTable* table, char* reason,
                                     size_t reason_size) {
  (void)host_abi_version;
  (void)reason;
  (void)reason_size;
  table->abi_version = FG_PLUGIN_ABI_VERSION;
  table->name = "view_probe";
  table->types = kTypes;
  table->type_count = 1;
  return 1;
}
