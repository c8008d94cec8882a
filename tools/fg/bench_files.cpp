// The output folder's checks (see bench_files.hpp).
#include "tools/fg/bench_files.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "framegraph/core/read.hpp"

namespace fg::cli::bench {
namespace {

namespace fs = std::filesystem;

bool all_of_chars(std::string_view s, int (*pred)(int)) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [&](char c) { return pred(static_cast<unsigned char>(c)) != 0; });
}

int is_lower_hex(int c) { return std::isdigit(c) || (c >= 'a' && c <= 'f'); }

// The first entry of `dir` by name, or empty when it has none (or cannot be listed: `ec`).
std::string first_entry(const std::string& dir, std::error_code& ec) {
  std::string first;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (first.empty() || name < first) first = name;
  }
  return first;
}

// Why `path` cannot be what fg writes there (`folder`: a folder, else a file); empty when it can.
std::string kind_problem(const std::string& path, bool folder) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || st.type() == fs::file_type::not_found) return "";
  if (st.type() == fs::file_type::symlink)
    return "is a symbolic link; fg writes its own " + std::string(folder ? "folder" : "file") + " there";
  if (folder) return st.type() == fs::file_type::directory ? "" : "is not a folder; fg writes a folder there";
  if (st.type() == fs::file_type::regular) return "";
  return st.type() == fs::file_type::directory ? "is a folder; fg writes a file there" : "is not a regular file";
}

}  // namespace

bool is_run_file(std::string_view text) {
  for (std::string_view title : {kBenchTitle, kTuneTitle})
    if (text.size() > title.size() && text.substr(0, title.size()) == title && text[title.size()] == '\n')
      return text.find("\ngraph ") != std::string_view::npos;
  return false;
}

std::vector<std::string> out_files(bool tune) {
  std::vector<std::string> f = {"run.txt",      "results.jsonl", "results.csv",
                                "results.json", "report.html",   "plots/frame.png"};
  if (tune) f.push_back("tuned.yaml");
  return f;
}

std::vector<std::string> out_dirs() { return {"plots", "crops", "references"}; }

bool check_out_dir(const std::string& out, const std::vector<std::string>& files, const std::vector<std::string>& dirs,
                   bool force, Diagnostics& diags, bool& usage) {
  usage = false;
  std::error_code ec;
  const fs::file_status st = fs::status(out, ec);
  if (st.type() == fs::file_type::not_found) return true;  // made when the measurements start
  if (ec || st.type() != fs::file_type::directory) {
    diags.error({out, 0, 0}, "--out is not a folder" + (ec ? ": " + ec.message() : std::string()),
                "pick a new folder for the results");
    usage = true;
    return false;
  }
  const std::string first = first_entry(out, ec);
  if (ec) {
    diags.error({out, 0, 0}, "cannot list the --out folder: " + ec.message(), "check its permissions");
    return false;
  }
  const std::string run = out + "/run.txt";
  Diagnostics rd;
  const bool ours = !first.empty() && regular_file_problem(run).empty() && [&] {
    const auto text = read_bounded(run, {1u << 20, "run.txt of fg bench", ""}, rd);
    return text && is_run_file(*text);
  }();
  if (!first.empty() && !ours && !force) {
    diags.error(
        {out, 0, 0},
        "--out is not empty and was not made by fg bench or fg tune (it holds '" + first + "' and no run.txt of fg's)",
        "pick a new or empty folder, or pass --force to write fg's files beside what is there (only the "
        "files fg writes are replaced)");
    usage = true;
    return false;
  }
  bool ok = true;
  for (const auto& d : dirs)
    if (const std::string why = kind_problem(out + "/" + d, true); !why.empty())
      diags.error({out + "/" + d, 0, 0}, why, "move it away, or pick another --out"), ok = false;
  for (const auto& f : files)
    if (const std::string why = kind_problem(out + "/" + f, false); !why.empty())
      diags.error({out + "/" + f, 0, 0}, why, "move it away, or pick another --out"), ok = false;
  return ok;
}

bool is_crop_name(std::string_view name) {
  if (!name.ends_with(".png")) return false;
  name.remove_suffix(4);
  if (name.starts_with("ref_")) return all_of_chars(name.substr(4), [](int c) { return std::isdigit(c); });
  if (!name.starts_with("c") || !(name.ends_with("_out") || name.ends_with("_err"))) return false;
  return all_of_chars(name.substr(1, name.size() - 5), is_lower_hex);
}

bool remove_crops(const std::string& dir, Diagnostics& diags) {
  std::error_code ec;
  if (fs::symlink_status(dir, ec).type() != fs::file_type::directory) return true;
  std::vector<fs::path> ours;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code kind;
    if (it->symlink_status(kind).type() == fs::file_type::regular && is_crop_name(it->path().filename().string()))
      ours.push_back(it->path());
  }
  if (ec) {
    diags.error({dir, 0, 0}, "cannot list the crops folder: " + ec.message(), "check its permissions");
    return false;
  }
  for (const auto& p : ours)
    if (!fs::remove(p, ec) && ec) {
      diags.error({p.string(), 0, 0}, "cannot remove an old crop: " + ec.message(), "check the folder's permissions");
      return false;
    }
  return true;
}

}  // namespace fg::cli::bench
