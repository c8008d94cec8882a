/* A shared library that is not a pass plugin: it exports no fg_plugin_entry. */
__attribute__((visibility("default"))) int not_a_plugin(void) { return 42; }
