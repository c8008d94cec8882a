#include "framegraph/reload/shader_watcher.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "framegraph/vk/shader_overrides.hpp"

#ifndef FG_BUILT_SHADER_DIR
#define FG_BUILT_SHADER_DIR ""
#endif
#ifndef FG_GLSLANG_VALIDATOR
#define FG_GLSLANG_VALIDATOR "glslangValidator"
#endif

namespace fg::reload {
namespace {

std::string quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace

ShaderWatcher::ShaderWatcher(Options o) : o_(std::move(o)) {
  if (o_.from.empty() && !o_.to.empty()) o_.from = FG_BUILT_SHADER_DIR;
  if (o_.glslang.empty())
    o_.glslang = std::filesystem::exists(FG_GLSLANG_VALIDATOR) ? FG_GLSLANG_VALIDATOR : "glslangValidator";
}

std::string ShaderWatcher::mapped(const std::string& path) const {
  if (!o_.from.empty() && path.rfind(o_.from, 0) == 0) return o_.to + path.substr(o_.from.size());
  return path;
}

std::string ShaderWatcher::source_problem() const {
  if (o_.to.empty()) return {};
  std::error_code ec;
  const auto type = std::filesystem::status(o_.to, ec).type();
  if (type == std::filesystem::file_type::not_found) return "there is no such folder";
  if (type != std::filesystem::file_type::directory) return "it is not a folder";
  for (const auto& s : vk::registered_shaders()) {
    if (o_.from.empty() || s.path.rfind(o_.from, 0) != 0) continue;
    if (!std::filesystem::is_regular_file(mapped(s.path), ec))
      return "it holds no " + s.path.substr(o_.from.size()) + " (the folder is a copy of shaders/, each shader in it)";
  }
  return {};
}

std::map<std::string, std::int64_t> ShaderWatcher::scan() const {
  std::map<std::string, std::int64_t> out;
  auto stamp = [&](const std::filesystem::path& p) {
    std::error_code ec;
    const auto t = std::filesystem::last_write_time(p, ec);
    out[p.string()] = ec ? -1 : static_cast<std::int64_t>(t.time_since_epoch().count());
  };
  std::set<std::string> dirs;
  for (const auto& s : vk::registered_shaders()) {
    stamp(mapped(s.path));
    for (const auto& d : s.includes) dirs.insert(mapped(d));
  }
  for (const auto& d : dirs) {
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(d, ec); !ec && it != std::filesystem::end(it);
         it.increment(ec)) {
      const auto ext = it->path().extension();
      if (it->is_regular_file(ec) && (ext == ".glsl" || ext == ".h")) stamp(it->path());
    }
  }
  return out;
}

ShaderWatcher::Result ShaderWatcher::poll(Diagnostics& diags) {
  auto now = scan();
  if (!primed_) {
    stamps_ = std::move(now);
    primed_ = true;
    return Result::unchanged;
  }
  if (now == stamps_) return Result::unchanged;
  // The sources that changed are compiled again; a changed include (.glsl, .h) compiles them all.
  std::set<std::string> changed;
  bool include_changed = false;
  for (const auto& [file, t] : now) {
    const auto it = stamps_.find(file);
    if (it != stamps_.end() && it->second == t) continue;
    const auto ext = std::filesystem::path(file).extension();
    if (ext == ".glsl" || ext == ".h") include_changed = true;
    changed.insert(file);
  }
  stamps_ = now;
  return compile([&](const std::string& src) { return include_changed || changed.count(src) > 0; }, diags);
}

ShaderWatcher::Result ShaderWatcher::compile_all(Diagnostics& diags, const std::function<bool(const std::string&)>& which) {
  std::set<std::string> picked;
  for (const auto& s : vk::registered_shaders())
    if (!which || which(s.path)) picked.insert(mapped(s.path));
  return compile([&](const std::string& src) { return picked.count(src) > 0; }, diags);
}

ShaderWatcher::Result ShaderWatcher::compile(const std::function<bool(const std::string&)>& pick,
                                             Diagnostics& diags) const {
  // Swapped in only when every one compiled.
  const std::string tmp = (std::filesystem::temp_directory_path() / ("fg-shaders-" + std::to_string(::getpid()))).string();
  std::error_code ec;
  std::filesystem::create_directories(tmp, ec);
  std::vector<std::pair<std::string, std::vector<std::uint32_t>>> compiled;
  const std::regex where(R"(^(?:ERROR|WARNING): ([^:]+):(\d+): (.*)$)");
  bool ok = true;
  int n = 0;
  for (const auto& s : vk::registered_shaders()) {
    const std::string src = mapped(s.path), out = tmp + "/" + std::to_string(n++) + ".spv";
    if (!pick(src)) continue;
    std::string cmd = quote(o_.glslang) + " -V --target-env vulkan1.2";
    for (const auto& d : s.includes) cmd += " -I" + quote(mapped(d));
    cmd += " -o " + quote(out) + " " + quote(src) + " 2>&1";
    std::string log;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[512];
      while (std::fgets(buf, sizeof buf, p)) log += buf;
      const int status = ::pclose(p);
      if (status != 0) {
        ok = false;
        bool reported = false;
        std::size_t start = 0;
        while (start < log.size()) {
          const auto end = log.find('\n', start);
          const std::string line = log.substr(start, end == std::string::npos ? std::string::npos : end - start);
          start = end == std::string::npos ? log.size() : end + 1;
          std::smatch m;
          if (std::regex_match(line, m, where) && line.rfind("ERROR", 0) == 0) {
            diags.error({m[1].str(), std::stoi(m[2].str()), 1}, "shader does not compile: " + m[3].str(),
                        "fix the shader; the last good build keeps running");
            reported = true;
          }
        }
        if (!reported)
          diags.error({src, 0, 0}, "shader does not compile: " + log, "fix the shader; the last good build keeps running");
        continue;
      }
    } else {
      diags.error({src, 0, 0}, "cannot run " + o_.glslang, "install glslang-tools");
      ok = false;
      continue;
    }
    std::ifstream f(out, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), words.size() * 4);
    if (words.empty()) {
      diags.error({src, 0, 0}, "the compiler wrote no SPIR-V", "");
      ok = false;
      continue;
    }
    compiled.emplace_back(s.path, std::move(words));
  }
  std::filesystem::remove_all(tmp, ec);
  if (!ok) return Result::failed;
  for (auto& [path, words] : compiled) vk::set_shader_override(path, std::move(words));
  return Result::recompiled;
}

}  // namespace fg::reload
