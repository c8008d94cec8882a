#include "framegraph/core/name.hpp"

#include <algorithm>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace fg {

void Name::set_heap(char* p, std::size_t size, std::size_t capacity) noexcept {
  std::memcpy(bytes_, &p, sizeof p);
  const auto n = static_cast<std::uint32_t>(size);
  std::memcpy(bytes_ + 8, &n, sizeof n);
  const std::size_t cap = std::min<std::size_t>(capacity, (std::size_t{1} << 24) - 1);
  for (int i = 0; i < 3; ++i) bytes_[12 + i] = static_cast<char>((cap >> (8 * i)) & 0xff);
  bytes_[kInline] = static_cast<char>(kHeapTag);
}

char* Name::new_buffer(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("fg::Name: name too long");
  return new char[n + 1];
}

void Name::init_heap(std::string_view s) {
  char* p = new_buffer(s.size());
  std::memcpy(p, s.data(), s.size());
  p[s.size()] = '\0';
  set_heap(p, s.size(), s.size());
}

void Name::assign_slow(std::string_view s) {
  if (!inline_name() && s.size() <= heap_capacity()) {
    // The buffer stays: std::memmove, since `s` may be a view of this very name.
    char* p = heap_data();
    std::memmove(p, s.data(), s.size());
    p[s.size()] = '\0';
    set_heap(p, s.size(), heap_capacity());
    return;
  }
  Name fresh(s);  // made before the old buffer goes, which `s` may view
  *this = std::move(fresh);
}

Name Name::joined(std::string_view a, std::string_view b) {
  const std::size_t n = a.size() + b.size();
  if (n <= kInline) {
    char both[kInline];
    std::memcpy(both, a.data(), a.size());
    std::memcpy(both + a.size(), b.data(), b.size());
    return Name(std::string_view(both, n));
  }
  char* p = new_buffer(n);  // filled in place: no std::string in between
  std::memcpy(p, a.data(), a.size());
  std::memcpy(p + a.size(), b.data(), b.size());
  p[n] = '\0';
  Name out;
  out.set_heap(p, n, n);
  return out;
}

std::ostream& operator<<(std::ostream& os, const Name& n) { return os << n.view(); }

}  // namespace fg
