#include "framegraph/reload/live_graph.hpp"

#include <fstream>
#include <sstream>

#include "framegraph/yaml/loader.hpp"

namespace fg::reload {
namespace {

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

}  // namespace

LiveGraph::LiveGraph(vk::Context& ctx, std::string path, const Registry& reg, const vk::PassLibrary& lib,
                     vk::GpuGraphOptions options, Diagnostics& diags, Edit edit)
    : ctx_(ctx), path_(std::move(path)), reg_(reg), lib_(lib), options_(std::move(options)), edit_(std::move(edit)) {
  if (!read_text(path_, text_)) {
    diags.error({path_, 0, 0}, "cannot open the file", "check the path");
    return;
  }
  GraphDesc d;
  auto g = build(text_, d, diags);
  if (!g) return;
  desc_ = std::move(d);
  current_ = std::move(g);
}

LiveGraph::~LiveGraph() = default;

std::unique_ptr<vk::GpuGraph> LiveGraph::build(const std::string& text, GraphDesc& desc, Diagnostics& diags) {
  auto loaded = yaml::load_graph_string(text, path_, reg_, diags);
  if (!loaded) return nullptr;
  if (edit_ && !edit_(*loaded, diags)) return nullptr;
  auto g = std::make_unique<vk::GpuGraph>(ctx_, *loaded, lib_, options_, diags);
  if (!g->ok()) return nullptr;
  desc = std::move(*loaded);
  return g;
}

void LiveGraph::watch_shaders(ShaderWatcher::Options o) {
  shaders_ = std::make_unique<ShaderWatcher>(std::move(o));
  Diagnostics scratch;
  shaders_->poll(scratch);  // takes note of the files as they are
}

LiveGraph::Result LiveGraph::poll(Diagnostics& diags, std::vector<std::string>* carried) {
  retired_.reset();  // the caller waited for the frame that last used it
  bool recompiled = false;
  if (shaders_) {
    const auto r = shaders_->poll(diags);
    if (r == ShaderWatcher::Result::failed) return Result::failed;
    recompiled = r == ShaderWatcher::Result::recompiled;
  }
  std::string text;
  const bool readable = read_text(path_, text);  // a file being replaced reads again next time
  if (!recompiled && (!readable || text == text_)) return Result::unchanged;
  if (readable) text_ = text;
  text = text_;
  GraphDesc d;
  auto g = build(text, d, diags);
  if (!g) return Result::failed;
  const auto names = current_ ? g->carry_history_from(*current_) : std::vector<std::string>{};
  if (carried) *carried = names;
  retired_ = std::move(current_);  // its images are copied from by the new graph's first frame
  current_ = std::move(g);
  desc_ = std::move(d);
  ++reloads_;
  return Result::reloaded;
}

}  // namespace fg::reload
