#pragma once
// Symbol: an interned name. Every Symbol of one name points at the same process-wide copy of it,
// so a Symbol is one pointer, copied and compared as one. For names from a bounded vocabulary:
// source files, pass types (registry keys) and slot names (which pass types declare); not for
// resource or pass names, which a program may generate without bound. The names live for the
// rest of the process: it keeps one copy of each distinct name it has interned.

#include <iosfwd>
#include <string>
#include <string_view>

namespace fg {

class Symbol {
 public:
  Symbol() = default;
  // Implicit: a name is a Symbol wherever one is wanted.
  Symbol(std::string_view name);                                           // NOLINT(google-explicit-constructor)
  Symbol(const std::string& name) : Symbol(std::string_view(name)) {}      // NOLINT(google-explicit-constructor)
  Symbol(const char* name) : Symbol(std::string_view(name ? name : "")) {}  // NOLINT(google-explicit-constructor)

  const std::string& str() const;
  operator const std::string&() const { return str(); }  // NOLINT(google-explicit-constructor)
  bool empty() const { return name_ == nullptr; }

  friend bool operator==(const Symbol& a, const Symbol& b) { return a.name_ == b.name_; }
  friend bool operator==(const Symbol& a, const std::string& b) { return a.str() == b; }
  friend bool operator==(const Symbol& a, std::string_view b) { return a.str() == b; }
  friend bool operator==(const Symbol& a, const char* b) { return a.str() == std::string_view(b ? b : ""); }

  friend std::string operator+(const std::string& a, const Symbol& b) { return a + b.str(); }
  friend std::string operator+(const Symbol& a, const std::string& b) { return a.str() + b; }
  friend std::string operator+(const char* a, const Symbol& b) { return a + b.str(); }
  friend std::string operator+(const Symbol& a, const char* b) { return a.str() + b; }

 private:
  const std::string* name_ = nullptr;  ///< null: the empty name
};

std::ostream& operator<<(std::ostream& os, const Symbol& s);

}  // namespace fg
