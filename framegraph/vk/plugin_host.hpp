#pragma once
// Loads pass plugins (shared libraries speaking framegraph/plugin/fg_plugin.h) and registers
// their types the way built-in types are registered: each schema joins the Registry (so the YAML
// loader, `fg passes` and swap checks see it) and each implementation joins a PassLibrary.
//
// Loading a plugin runs its code: only call load() for a library the user named.

#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::vk {

class PluginHost {
 public:
  PluginHost();
  /// Unloads the libraries: every GpuGraph built with their types must be gone by then.
  ~PluginHost();
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;

  /// Loads the library at `path`, offers it this host's ABI version, checks the version it
  /// answers with and every type it declares (schema_problems, and names `reg` already has), and
  /// adds the types to `reg`. On any problem: an error naming the file in `diags`, false, and
  /// nothing added (the library is unloaded again).
  ///
  /// `path` is a file, never a name to search for: a relative path is the working directory's
  /// (`x.so` is `./x.so`), and LD_LIBRARY_PATH and the system's folders are never looked in. The
  /// file is checked before dlopen sees it (plugin_file_problem: a regular file, an ELF shared
  /// object for this machine, not truncated). Every string the plugin gives is checked or made
  /// printable: a name with control characters or bytes that are not UTF-8 refuses the plugin,
  /// and its docs and messages reach terminals and JSON with such bytes escaped.
  bool load(const std::string& path, Registry& reg, Diagnostics& diags);

  /// Adds the schemas (where `lib` lacks them) and implementations of every loaded type to `lib`.
  void add_to(PassLibrary& lib) const;

  /// The loaded types' names, in load order.
  std::vector<std::string> type_names() const;
  /// The file a type came from; empty for a type no plugin declared.
  std::string source_of(const std::string& type) const;

 private:
  struct Plugin;
  std::vector<std::unique_ptr<Plugin>> plugins_;
};

}  // namespace fg::vk
