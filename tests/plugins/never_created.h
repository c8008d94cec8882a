/* The functions of a test plugin whose passes are never created: the host's loading checks and
 * `fg passes` are what its tests look at. `create` refuses, saying so. */
#ifndef FG_TEST_NEVER_CREATED_H
#define FG_TEST_NEVER_CREATED_H

#include <stdio.h>

#include "framegraph/plugin/fg_plugin.h"

static void* create(const FgCreateInfo* info, char* error, size_t error_size) {
  (void)info;
  snprintf(error, error_size, "a test of the host's checks; its passes are never created");
  return NULL;
}
static void record(void* instance, const FgRecordInfo* info) {
  (void)instance;
  (void)info;
}
static void destroy(void* instance) { (void)instance; }

#endif
