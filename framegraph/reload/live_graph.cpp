#include "framegraph/reload/live_graph.hpp"

#include <sys/stat.h>

#include <ctime>

#include "framegraph/core/read.hpp"
#include "framegraph/yaml/loader.hpp"

namespace fg::reload {
namespace {

// A change this recent may be followed by another one with the same times (file times move in
// clock ticks, not nanoseconds): such a file is read again at the next look.
constexpr std::int64_t kSettleNs = 2'000'000'000;

std::int64_t ns(const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec; }

std::optional<std::string> read_graph(const std::string& path, Diagnostics& diags) {
  return read_bounded(
      path,
      {yaml::LoadLimits{}.max_file_bytes, "pipeline file", "a pipeline is a few kilobytes; is this the right file?"},
      diags);
}

}  // namespace

LiveGraph::LiveGraph(vk::Context& ctx, std::string path, const Registry& reg, const vk::PassLibrary& lib,
                     vk::GpuGraphOptions options, Diagnostics& diags, Edit edit)
    : ctx_(ctx), path_(std::move(path)), reg_(reg), lib_(lib), options_(std::move(options)), edit_(std::move(edit)) {
  bool failed = false;
  auto text = read_if_changed(diags, failed);
  if (!text) {
    if (!failed) read_graph(path_, diags);  // stat failed: the read says why
    return;
  }
  text_ = std::move(*text);
  GraphDesc d;
  auto g = build(text_, d, diags);
  if (!g) return;
  desc_ = std::move(d);
  current_ = std::move(g);
}

std::optional<std::string> LiveGraph::read_if_changed(Diagnostics& diags, bool& failed) {
  failed = false;
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return std::nullopt;  // being replaced: looked at again next time
  const Stamp now{static_cast<std::uint64_t>(st.st_dev),
                  static_cast<std::uint64_t>(st.st_ino),
                  static_cast<std::uint64_t>(st.st_size),
                  ns(st.st_mtim),
                  ns(st.st_ctim),
                  static_cast<unsigned>(st.st_mode)};
  if (now == seen_ && settled_) return std::nullopt;
  timespec clock{};
  ::clock_gettime(CLOCK_REALTIME, &clock);
  seen_ = now;  // taken before the read, so an edit during it shows at the next look
  settled_ = ns(clock) - std::max(now.mtime_ns, now.ctime_ns) > kSettleNs;
  Diagnostics rd;
  auto text = read_graph(path_, rd);
  if (!text) {
    const std::string why = rd.format();
    if (why == read_error_) return std::nullopt;  // reported already
    read_error_ = why;
    diags.append(rd);
    failed = true;
    return std::nullopt;
  }
  read_error_.clear();
  return text;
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
  bool unreadable = false;
  const auto text = read_if_changed(diags, unreadable);
  if (unreadable) return Result::failed;  // a new reason; graph() is still the last good one
  if (!recompiled && (!text || *text == text_)) return Result::unchanged;
  if (text) text_ = *text;
  GraphDesc d;
  auto g = build(text_, d, diags);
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
