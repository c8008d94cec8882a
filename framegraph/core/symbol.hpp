#pragma once
// Symbol: an interned name. Every Symbol of one name holds the same 32-bit id, the index of the
// process-wide copy of that name, so a Symbol is copied and compared as one 4-byte integer, and a
// source location or slot that holds one packs with the 4-byte fields beside it. For names from
// a bounded vocabulary: source files, pass types (registry keys) and slot names (which pass types
// declare); not for resource or pass names, which a program may generate without bound. The
// names live for the rest of the process: it keeps one copy of each distinct name it has
// interned.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

namespace fg {

class Symbol {
 public:
  Symbol() = default;
  // Implicit: a name is a Symbol wherever one is wanted. The empty name (an abstract pass's
  // slot and type) is made inline, without a call into the table.
  Symbol(std::string_view name) : id_(name.empty() ? 0 : intern(name)) {}  // NOLINT(google-explicit-constructor)
  Symbol(const std::string& name) : Symbol(std::string_view(name)) {}      // NOLINT(google-explicit-constructor)
  Symbol(const char* name) : Symbol(std::string_view(name ? name : "")) {}  // NOLINT(google-explicit-constructor)

  /// The name. Reads the table without a lock: a Symbol's id is published after its name is.
  const std::string& str() const;
  operator const std::string&() const { return str(); }  // NOLINT(google-explicit-constructor)
  bool empty() const { return id_ == 0; }

  friend bool operator==(const Symbol& a, const Symbol& b) { return a.id_ == b.id_; }
  friend bool operator==(const Symbol& a, const std::string& b) { return a.str() == b; }
  friend bool operator==(const Symbol& a, std::string_view b) { return a.str() == b; }
  friend bool operator==(const Symbol& a, const char* b) { return a.str() == std::string_view(b ? b : ""); }

  friend std::string operator+(const std::string& a, const Symbol& b) { return a + b.str(); }
  friend std::string operator+(const Symbol& a, const std::string& b) { return a.str() + b; }
  friend std::string operator+(const char* a, const Symbol& b) { return a + b.str(); }
  friend std::string operator+(const Symbol& a, const char* b) { return a.str() + b; }

 private:
  static std::uint32_t intern(std::string_view name);  // `name` not empty
  std::uint32_t id_ = 0;  ///< 0: the empty name; else 1 + the name's index in the table (symbol.cpp)
};

std::ostream& operator<<(std::ostream& os, const Symbol& s);

}  // namespace fg
