#include "framegraph/core/symbol.hpp"

#include <functional>
#include <mutex>
#include <ostream>
#include <string_view>
#include <unordered_set>

namespace fg {

namespace {
// Looks a std::string_view up without making a std::string of it.
struct NameHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};
}  // namespace

Symbol::Symbol(std::string_view name) {
  if (name.empty()) return;
  // Node-based, so a name's address stays put as the set grows; never shrinks.
  static std::mutex mutex;
  static auto* names =
      new std::unordered_set<std::string, NameHash, std::equal_to<>>();  // outlives every static Symbol
  const std::lock_guard<std::mutex> lock(mutex);
  // Found first: emplace would make a node (an allocation) only to drop it for a known name.
  auto it = names->find(name);
  if (it == names->end()) it = names->emplace(name).first;
  name_ = &*it;
}

const std::string& Symbol::str() const {
  static const std::string kEmpty;
  return name_ ? *name_ : kEmpty;
}

std::ostream& operator<<(std::ostream& os, const Symbol& s) { return os << s.str(); }

}  // namespace fg
