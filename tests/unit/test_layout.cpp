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

TEST(Layout, NoLibraryOrToolCodeNamesAPassFamily) {
  const Registry reg = passes::builtin_registry();
  std::map<std::string, std::vector<std::string>> types;  // family -> its type names
  for (const auto& name : reg.names()) types[reg.find(name)->family].push_back(name);
  ASSERT_GE(types.size(), 8u);
  const std::filesystem::path root = FG_SOURCE_DIR;
  std::vector<std::string> found;
  for (const char* dir : {"framegraph", "tools/fg"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(root / dir)) {
      const auto ext = e.path().extension();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      std::ifstream in(e.path());
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string code = code_of(ss.str());
      const std::string file = std::filesystem::relative(e.path(), root).string();
      for (const auto& [family, names] : types) {
        if (code.find("\"passes/" + family + "/") != std::string::npos)
          found.push_back(file + " includes from passes/" + family + "/");
        for (const auto& n : names)
          if (code.find('"' + n + '"') != std::string::npos) found.push_back(file + " names type '" + n + "'");
      }
    }
  std::string list;
  for (const auto& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << "find the pass by its type's roles (PassRoles) instead:" << list;
}

}  // namespace
}  // namespace fg
