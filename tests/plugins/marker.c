/* A shared library whose constructor leaves a mark in the file FG_TEST_MARK names. The plugin
 * tests put it where a search of LD_LIBRARY_PATH would find it under a plugin's name: the mark
 * says it was loaded (its code ran) where only the file beside the graph should have been. */
#include <stdio.h>
#include <stdlib.h>

__attribute__((constructor)) static void leave_mark(void) {
  const char* path = getenv("FG_TEST_MARK");
  if (!path) return;
  FILE* f = fopen(path, "w");
  if (!f) return;
  fputs("loaded\n", f);
  fclose(f);
}

__attribute__((visibility("default"))) int not_a_plugin_either(void) { return 7; }
