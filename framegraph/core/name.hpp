#pragma once
// Name: the string type of resource and pass names in a graph's description and plan. 16 bytes
// against std::string's 32: a name of up to 15 bytes, which is most of them, sits inline, NUL
// terminated, and a longer one on the heap (whose buffer then serves any shorter name assigned
// to it, as std::string keeps its capacity). A graph holds a name for every resource, pass and
// access, and its plan holds them again, so the size is most of what a large graph weighs. Inline
// names copy, compare and hash as two words.
//
// Reads like a const std::string: converts to std::string_view and to std::string, compares with
// both and with C strings, concatenates with std::string and C strings.

#include <bit>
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
      copy_words(o);
    else if (o.size() <= kInline)
      set_inline(o.view());
    else
      init_heap(o.view());
  }
  Name(Name&& o) noexcept {
    copy_words(o);
    o.set_inline(0);
  }
  Name& operator=(const Name& o) {
    if (this != &o) {
      if (o.inline_name() && inline_name())
        copy_words(o);
      else
        assign(o.view());
    }
    return *this;
  }
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      release();
      copy_words(o);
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
  /// Empties the name; one on the heap keeps its buffer, as std::string keeps its capacity.
  void clear() noexcept {
    if (inline_name()) {
      set_inline(0);
    } else {
      heap_data()[0] = '\0';
      set_heap(heap_data(), 0, heap_capacity());
    }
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

  /// Equal names hash alike, wherever they are stored. An inline name hashes its two words, with
  /// no branch on its length.
  std::size_t hash() const noexcept {
    if (inline_name()) return hash_words(word(0), word(1));
    const std::string_view v = view();
    if (v.size() > kInline) return std::hash<std::string_view>{}(v);
    std::uint64_t w0, w1;  // a short name kept on the heap: the words it would have inline
    pack(v, w0, w1);
    return hash_words(w0, w1);
  }

  bool ends_with(std::string_view s) const noexcept { return view().ends_with(s); }
  bool starts_with(std::string_view s) const noexcept { return view().starts_with(s); }

  /// Inline names are canonical (zero after the last byte), so two compare as their two words.
  friend bool operator==(const Name& a, const Name& b) noexcept {
    if (a.inline_name() && b.inline_name()) return a.word(0) == b.word(0) && a.word(1) == b.word(1);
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
  // A name is read and written as two 8-byte words, never as bytes and then as a whole: a load
  // that spans several recent smaller stores waits for them to retire instead of forwarding.
  std::uint64_t word(int i) const noexcept {
    std::uint64_t w;
    std::memcpy(&w, bytes_ + 8 * i, sizeof w);
    return w;
  }
  void set_words(std::uint64_t w0, std::uint64_t w1) noexcept {
    std::memcpy(bytes_, &w0, sizeof w0);
    std::memcpy(bytes_ + 8, &w1, sizeof w1);
  }
  void copy_words(const Name& o) noexcept { set_words(o.word(0), o.word(1)); }
  static std::uint64_t load(const char* p, std::size_t bytes) noexcept {  // 1 to 8 bytes
    std::uint64_t w = 0;
    std::memcpy(&w, p, bytes);
    return w;
  }
  void set_inline(std::size_t n) noexcept { set_inline(std::string_view("\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", n)); }
  void set_inline(std::string_view s) noexcept {  // reads `s` whole before it writes
    std::uint64_t w0, w1;
    pack(s, w0, w1);
    set_words(w0, w1);
  }
  // The two words of `s` inline (at most kInline bytes, zero after them, then the tag), made
  // without a call to memcpy: the bytes are read as words that overlap (the first and last eight,
  // four, or single bytes) and never past `s`.
  static void pack(std::string_view s, std::uint64_t& w0, std::uint64_t& w1) noexcept {
    const char* p = s.data();
    const std::size_t n = s.size();
    if constexpr (std::endian::native == std::endian::little) {
      w0 = 0;
      w1 = 0;
      if (n >= 8) {
        w0 = load(p, 8);
        if (n > 8) w1 = load(p + n - 8, 8) >> (8 * (16 - n));  // bytes 8 .. n-1
      } else if (n >= 4) {
        w0 = load(p, 4) | load(p + n - 4, 4) << (8 * (n - 4));
      } else if (n > 0) {
        w0 = load(p, 1) | load(p + n / 2, 1) << (8 * (n / 2)) | load(p + n - 1, 1) << (8 * (n - 1));
      }
      w1 |= static_cast<std::uint64_t>(kInline - n) << 56;
    } else {
      char b[16] = {};
      std::memcpy(b, p, n);
      b[kInline] = static_cast<char>(kInline - n);
      std::memcpy(&w0, b, 8);
      std::memcpy(&w1, b + 8, 8);
    }
  }
  static std::size_t hash_words(std::uint64_t w0, std::uint64_t w1) noexcept {
    std::uint64_t h = (w0 ^ 0x9e3779b97f4a7c15ull) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 29) ^ w1) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(h ^ (h >> 32));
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
  static char* new_buffer(std::size_t n);  // room for n bytes and a NUL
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
