#pragma once
// Hot reload: a pipeline file kept live on the device. Between frames, poll() looks at the file
// (stat, not a read: a file is read again only when its size, times or inode changed, or its last
// change is too recent for the clock to tell two edits apart), reads it within the loader's size
// limit, and when its text changed loads and builds the new graph, and swaps it in with the old graph's
// history carried over where a resource keeps its name, format and extent. A bad edit (YAML,
// schema, a graph that does not build) keeps the last good graph running and reports why, with
// file:line:column.
//
// With watch_shaders(), an edited shader (or a file it includes) is compiled again and the graph
// rebuilt with it the same way (ShaderWatcher). Plugin libraries are not re-read.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/reload/shader_watcher.hpp"
#include "framegraph/vk/gpu_graph.hpp"

namespace fg::reload {

class LiveGraph {
 public:
  /// Changes applied to each loaded graph before it is built (the command line's --set, say);
  /// false with an error in `diags` rejects the graph.
  using Edit = std::function<bool(GraphDesc&, Diagnostics&)>;

  /// Loads and builds `path`. Errors go to `diags` and leave ok() false.
  LiveGraph(vk::Context& ctx, std::string path, const Registry& reg, const vk::PassLibrary& lib,
            vk::GpuGraphOptions options, Diagnostics& diags, Edit edit = {});
  ~LiveGraph();
  LiveGraph(const LiveGraph&) = delete;
  LiveGraph& operator=(const LiveGraph&) = delete;

  bool ok() const { return current_ != nullptr; }
  /// The graph to record this frame.
  vk::GpuGraph& graph() { return *current_; }
  const GraphDesc& desc() const { return desc_; }

  enum class Result {
    unchanged,  ///< the file's text is what was loaded last (or what failed last)
    reloaded,   ///< the new graph is graph() now
    failed,     ///< the edit does not load or build: graph() is still the last good one
  };
  /// Call between frames, once the last frame recorded has completed. On `reloaded`, `carried`
  /// (when given) receives the history resources the new graph took over.
  Result poll(Diagnostics& diags, std::vector<std::string>* carried = nullptr);
  /// Also watch the shaders' sources: a change compiles them again and rebuilds the graph.
  void watch_shaders(ShaderWatcher::Options o = {});
  /// How many times a new graph was swapped in.
  int reloads() const { return reloads_; }

 private:
  std::unique_ptr<vk::GpuGraph> build(const std::string& text, GraphDesc& desc, Diagnostics& diags);
  /// The file's text when it may have changed since the last look (nullopt: it did not, or it
  /// cannot be read now; a new reason it cannot be read is reported in `diags` and sets `failed`).
  std::optional<std::string> read_if_changed(Diagnostics& diags, bool& failed);

  /// What stat says of the file: any change in it is an edit to read.
  struct Stamp {
    std::uint64_t dev = 0, ino = 0, size = 0;
    std::int64_t mtime_ns = 0, ctime_ns = 0;
    unsigned mode = 0;
    bool operator==(const Stamp&) const = default;
  };

  vk::Context& ctx_;
  std::string path_;
  const Registry& reg_;
  const vk::PassLibrary& lib_;
  vk::GpuGraphOptions options_;
  Edit edit_;
  std::string text_;        // the text last seen (loaded, or failed)
  Stamp seen_;              // the file as last read
  bool settled_ = false;    // seen_ is old enough that an edit since would show in it
  std::string read_error_;  // why the file could not be read at the last look; empty: it could
  GraphDesc desc_;
  std::unique_ptr<vk::GpuGraph> current_;
  std::unique_ptr<vk::GpuGraph> retired_;  // kept until the new graph's first frame has completed
  std::unique_ptr<ShaderWatcher> shaders_;
  int reloads_ = 0;
};

}  // namespace fg::reload
