#pragma once
// Name: the string type of resource and pass names in a graph's description and plan. 16 bytes
// against std::string's 32: a name of up to 15 bytes, which is most of them, sits inline, NUL
// terminated, and a longer one on the heap. A graph holds a name for every resource, pass and
// access, and its plan holds them again, so the size is most of what a large graph weighs. Inline
// names copy, compare and hash as two words.
//
// Reads like a const std::string: converts to std::string_view and to std::string, compares with
// both and with C strings, concatenates with std::string and C strings.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace fg {

class Name {
 public:
  static constexpr std::size_t kInline = 15;  ///< the longest name stored inline

  Name() noexcept { set_inline(0); }
  Name(std::string_view s) {  // NOLINT(google-explicit-constructor)
    if (s.size() <= kInline)
      set_inline(s);
    else
      init_heap(s);
  }
  Name(const std::string& s) : Name(std::string_view(s)) {}                    // NOLINT(google-explicit-constructor)
  Name(const char* s) : Name(s ? std::string_view(s) : std::string_view()) {}  // NOLINT(google-explicit-constructor)
  Name(const Name& o) {
    if (o.inline_name())
      std::memcpy(bytes_, o.bytes_, sizeof bytes_);
    else
      init_heap(o.view());
  }
  Name(Name&& o) noexcept {
    std::memcpy(bytes_, o.bytes_, sizeof bytes_);
    o.set_inline(0);
  }
  Name& operator=(const Name& o) {
    if (this != &o) {
      if (o.inline_name() && inline_name())
        std::memcpy(bytes_, o.bytes_, sizeof bytes_);
      else
        assign(o.view());
    }
    return *this;
  }
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      release();
      std::memcpy(bytes_, o.bytes_, sizeof bytes_);
      o.set_inline(0);
    }
    return *this;
  }
  Name& operator=(std::string_view s) {
    assign(s);
    return *this;
  }
  Name& operator=(const std::string& s) { return *this = std::string_view(s); }
  Name& operator=(const char* s) { return *this = (s ? std::string_view(s) : std::string_view()); }
  ~Name() { release(); }

  /// `a` followed by `b`, made without a std::string in between.
  static Name joined(std::string_view a, std::string_view b);

  /// Replaces the contents; a name on the heap keeps its buffer when the new one fits in it.
  void assign(std::string_view s) {
    if (s.size() <= kInline && inline_name())
      set_inline(s);  // reads `s` whole before it writes, so `s` may view this name
    else
      assign_slow(s);
  }
  void clear() noexcept {
    release();
    set_inline(0);
  }

  const char* data() const noexcept { return inline_name() ? bytes_ : heap_data(); }
  const char* c_str() const noexcept { return data(); }
  std::size_t size() const noexcept { return inline_name() ? kInline - tag() : heap_size(); }
  std::size_t length() const noexcept { return size(); }
  bool empty() const noexcept { return size() == 0; }
  const char* begin() const noexcept { return data(); }
  const char* end() const noexcept { return data() + size(); }

  std::string_view view() const noexcept { return {data(), size()}; }
  std::string str() const { return std::string(view()); }
  operator std::string_view() const noexcept { return view(); }  // NOLINT(google-explicit-constructor)
  operator std::string() const { return str(); }                 // NOLINT(google-explicit-constructor)

  /// Equal names hash alike. An inline name hashes its two words, with no branch on its length.
  std::size_t hash() const noexcept {
    if (!inline_name()) return std::hash<std::string_view>{}(view());
    std::uint64_t w[2];
    std::memcpy(w, bytes_, sizeof w);
    std::uint64_t h = (w[0] ^ 0x9e3779b97f4a7c15ull) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 29) ^ w[1]) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }

  bool ends_with(std::string_view s) const noexcept { return view().ends_with(s); }
  bool starts_with(std::string_view s) const noexcept { return view().starts_with(s); }

  /// Inline names are canonical (zero after the last byte), so two compare as their 16 bytes.
  friend bool operator==(const Name& a, const Name& b) noexcept {
    if (a.inline_name() && b.inline_name()) return std::memcmp(a.bytes_, b.bytes_, sizeof a.bytes_) == 0;
    return a.view() == b.view();
  }
  friend bool operator==(const Name& a, std::string_view b) noexcept { return a.view() == b; }
  friend bool operator==(const Name& a, const std::string& b) noexcept { return a.view() == std::string_view(b); }
  friend bool operator==(const Name& a, const char* b) noexcept {
    return a.view() == (b ? std::string_view(b) : std::string_view());
  }
  friend auto operator<=>(const Name& a, const Name& b) noexcept { return a.view() <=> b.view(); }
  friend auto operator<=>(const Name& a, std::string_view b) noexcept { return a.view() <=> b; }
  friend auto operator<=>(const Name& a, const std::string& b) noexcept { return a.view() <=> std::string_view(b); }
  friend auto operator<=>(const Name& a, const char* b) noexcept {
    return a.view() <=> (b ? std::string_view(b) : std::string_view());
  }

  friend std::string operator+(const std::string& a, const Name& b) { return std::string(a).append(b.view()); }
  friend std::string operator+(std::string&& a, const Name& b) { return std::move(a.append(b.view())); }
  friend std::string operator+(const Name& a, const std::string& b) { return a.str().append(b); }
  friend std::string operator+(const char* a, const Name& b) { return std::string(a).append(b.view()); }
  friend std::string operator+(const Name& a, const char* b) { return a.str().append(b); }
  friend std::string operator+(const Name& a, char b) { return a.str() + b; }
  friend std::string operator+(const Name& a, const Name& b) { return a.str().append(b.view()); }

 private:
  // bytes_[15] is the tag: 15 - size for an inline name (0 for 15 bytes, doubling as the NUL
  // terminator), kHeapTag for a name on the heap, whose pointer, size and capacity fill the rest.
  static constexpr unsigned char kHeapTag = 0xff;
  unsigned char tag() const noexcept { return static_cast<unsigned char>(bytes_[kInline]); }
  bool inline_name() const noexcept { return tag() != kHeapTag; }
  void set_inline(std::size_t n) noexcept {
    std::memset(bytes_, 0, sizeof bytes_);
    bytes_[kInline] = static_cast<char>(kInline - n);
  }
  // Up to kInline bytes, zero after them, without a call to memcpy: the bytes are read as words
  // that overlap (the first and last eight, four, or single bytes) and never past `s`.
  void set_inline(std::string_view s) noexcept {
    const char* p = s.data();
    const std::size_t n = s.size();
    char b[sizeof bytes_] = {};
    if (n >= 8) {
      std::memcpy(b, p, 8);
      std::memcpy(b + n - 8, p + n - 8, 8);
    } else if (n >= 4) {
      std::memcpy(b, p, 4);
      std::memcpy(b + n - 4, p + n - 4, 4);
    } else if (n > 0) {
      b[0] = p[0];
      b[n / 2] = p[n / 2];
      b[n - 1] = p[n - 1];
    }
    b[kInline] = static_cast<char>(kInline - n);
    std::memcpy(bytes_, b, sizeof bytes_);
  }
  char* heap_data() const noexcept {
    char* p;
    std::memcpy(&p, bytes_, sizeof p);
    return p;
  }
  std::size_t heap_size() const noexcept {
    std::uint32_t n;
    std::memcpy(&n, bytes_ + 8, sizeof n);
    return n;
  }
  // Bytes 12 to 14: the capacity, at most 2^24 - 1 (a larger buffer reads as that much, so a name
  // that would fit it gets a new one).
  std::size_t heap_capacity() const noexcept {
    const auto b = [this](int i) { return static_cast<std::size_t>(static_cast<unsigned char>(bytes_[i])); };
    return b(12) | b(13) << 8 | b(14) << 16;
  }
  void set_heap(char* p, std::size_t size, std::size_t capacity) noexcept;
  void init_heap(std::string_view s);
  void assign_slow(std::string_view s);
  void release() noexcept {
    if (!inline_name()) delete[] heap_data();
  }

  char bytes_[16];
};

static_assert(sizeof(Name) == 16);

std::ostream& operator<<(std::ostream& os, const Name& n);

}  // namespace fg

template <>
struct std::hash<fg::Name> {
  std::size_t operator()(const fg::Name& n) const noexcept { return n.hash(); }
};
