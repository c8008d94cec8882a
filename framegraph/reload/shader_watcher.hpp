#pragma once
// Hot reload of shaders: watches the GLSL sources the program's shaders were built from (and the
// .glsl/.h files of their include folders), and when one changes, compiles it again (every shader,
// when an include changed) with glslangValidator and puts the new SPIR-V in place (vk::set_shader_override), so graphs
// built afterwards use it. A compile error leaves the words in use alone and is reported with
// the source's file:line.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"

namespace fg::reload {

class ShaderWatcher {
 public:
  struct Options {
    std::string glslang;  ///< the compiler; empty: the one the build used, else `glslangValidator`
    /// Read the sources from another tree: a path starting with `from` is read under `to` instead
    /// (a copy of the shaders, or a tree that moved since the build). `from` empty with `to`
    /// given: the shaders/ folder the program was built from. Both empty: as built.
    std::string from, to;
  };
  explicit ShaderWatcher(Options o);
  ShaderWatcher() : ShaderWatcher(Options{}) {}

  enum class Result { unchanged, recompiled, failed };
  /// Looks for changed files since the last call (the first call only takes note of them).
  Result poll(Diagnostics& diags);
  /// Compiles now, from the mapped tree, every registered shader whose built-in source path
  /// `which` accepts (all when empty) and puts them in place when all compile: graphs built
  /// afterwards use them (a benchmark's baseline shaders from an older revision, say).
  Result compile_all(Diagnostics& diags, const std::function<bool(const std::string&)>& which = {});
  /// Why the tree the sources are read from (Options::to) cannot be one, as a sentence; empty
  /// when it can (or none was given): it must be a folder holding every shader the program has.
  std::string source_problem() const;
  /// The files watched.
  std::size_t watched() const { return stamps_.size(); }

 private:
  std::string mapped(const std::string& path) const;
  std::map<std::string, std::int64_t> scan() const;
  /// Compiles the registered shaders `pick` accepts (given the mapped source path) and swaps them
  /// in when all compile.
  Result compile(const std::function<bool(const std::string&)>& pick, Diagnostics& diags) const;

  Options o_;
  std::map<std::string, std::int64_t> stamps_;  // file -> modification time (ns)
  bool primed_ = false;
};

}  // namespace fg::reload
