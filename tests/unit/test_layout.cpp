// The house's layout, checked on the source tree: no library or tool code names a pass family
// (a type name as a string literal, or an include from the family's folder), so that a family
// is added or removed in its own folders and one add_subdirectory line, and the tools find
// passes by the roles their types declare. No GPU.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framegraph/registry/registry.hpp"
#include "passes/builtin.hpp"

namespace fg {
namespace {
namespace layout_test {

// `text` without its comments (// to the end of a line, /* ... */), which may name anything.
std::string code_of(const std::string& text) {
  std::string out;
  bool in_block = false, in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i], next = i + 1 < text.size() ? text[i + 1] : '\0';
    if (in_block) {
      if (c == '*' && next == '/') in_block = false, ++i;
      continue;
    }
    if (!in_string && c == '/' && next == '*') {
      in_block = true;
      ++i;
      continue;
    }
    if (!in_string && c == '/' && next == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      out += '\n';
      continue;
    }
    if (c == '"' && (i == 0 || text[i - 1] != '\\')) in_string = !in_string;
    out += c;
  }
  return out;
}

// Each built-in type by the folder of passes/ it lives in: its family's (passes/ssr for ssr.hiz),
// else its name's first part's (scene.lighting, of the `lighting` family, lives in passes/scene).
std::map<std::string, std::vector<std::string>> types_by_family() {
  const Registry reg = passes::builtin_registry();
  const std::filesystem::path passes = std::filesystem::path(FG_SOURCE_DIR) / "passes";
  std::map<std::string, std::vector<std::string>> types;  // folder -> its type names
  for (const auto& name : reg.names()) {
    const std::string& family = reg.find(name)->family;
    types[std::filesystem::is_directory(passes / family) ? family : name.substr(0, name.find('.'))].push_back(name);
  }
  return types;
}

// What the C++ files under `dir` (recursively or not) name of the families other than `own`:
// "FILE includes from passes/F/" and "FILE names type 'T'".
std::vector<std::string> names_of_other_families(const std::filesystem::path& dir, const std::string& own,
                                                 bool recursive) {
  const std::filesystem::path root = FG_SOURCE_DIR;
  std::vector<std::string> found;
  auto check = [&](const std::filesystem::directory_entry& e) {
    const auto ext = e.path().extension();
    if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) return;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string code = code_of(ss.str());
    const std::string file = std::filesystem::relative(e.path(), root).string();
    for (const auto& [family, names] : types_by_family()) {
      if (family == own) continue;
      if (code.find("\"passes/" + family + "/") != std::string::npos)
        found.push_back(file + " includes from passes/" + family + "/");
      for (const auto& n : names)
        if (code.find('"' + n + '"') != std::string::npos) found.push_back(file + " names type '" + n + "'");
    }
  };
  if (recursive)
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) check(e);
  else
    for (const auto& e : std::filesystem::directory_iterator(dir)) check(e);
  return found;
}

std::string listed(const std::vector<std::string>& found) {
  std::string list;
  for (const auto& f : found) list += "\n  " + f;
  return list;
}

TEST(Layout, NoLibraryOrToolCodeNamesAPassFamily) {
  ASSERT_GE(types_by_family().size(), 8u);
  const std::filesystem::path root = FG_SOURCE_DIR;
  std::vector<std::string> found;
  for (const char* dir : {"framegraph", "tools/fg"})
    for (auto& f : names_of_other_families(root / dir, "", true)) found.push_back(std::move(f));
  EXPECT_TRUE(found.empty()) << "find the pass by its type's roles (PassRoles) instead:" << listed(found);
}

// A family's folder (its passes, study and benchmark) names no other family, and nor do the files
// of passes/ that belong to none (the registration, the study graphs' loader): a study that needs
// another family's passes loads its graph from graphs/studies/ and turns knobs by pass name.
TEST(Layout, NoFamilysFolderNamesAnotherFamily) {
  const std::filesystem::path passes = std::filesystem::path(FG_SOURCE_DIR) / "passes";
  std::vector<std::string> found = names_of_other_families(passes, "", false);
  for (const auto& [family, names] : types_by_family()) {
    ASSERT_TRUE(std::filesystem::is_directory(passes / family)) << "no folder passes/" << family;
    for (auto& f : names_of_other_families(passes / family, family, true)) found.push_back(std::move(f));
  }
  EXPECT_TRUE(found.empty()) << "load the graph from graphs/studies/ and set params by pass name instead:"
                             << listed(found);
}

}  // namespace layout_test
}  // namespace
}  // namespace fg
