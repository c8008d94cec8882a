#include "framegraph/core/symbol.hpp"

#include <mutex>
#include <ostream>
#include <unordered_set>

namespace fg {

Symbol::Symbol(std::string_view name) {
  if (name.empty()) return;
  // Node-based, so a name's address stays put as the set grows; never shrinks.
  static std::mutex mutex;
  static auto* names = new std::unordered_set<std::string>();  // outlives every static Symbol
  const std::lock_guard<std::mutex> lock(mutex);
  name_ = &*names->emplace(name).first;
}

const std::string& Symbol::str() const {
  static const std::string kEmpty;
  return name_ ? *name_ : kEmpty;
}

std::ostream& operator<<(std::ostream& os, const Symbol& s) { return os << s.str(); }

}  // namespace fg
