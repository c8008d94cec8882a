#pragma once
// RAII owners for Vulkan handles: move-only, destroyed with the function they were given.

#include <vulkan/vulkan.h>

#include <functional>
#include <utility>

namespace fg::vk {

/// Owns one handle of type T; `destroy` runs once, when the owner dies or is reset.
template <typename T>
class Unique {
 public:
  Unique() = default;
  Unique(T handle, std::function<void(T)> destroy) : handle_(handle), destroy_(std::move(destroy)) {}
  Unique(const Unique&) = delete;
  Unique& operator=(const Unique&) = delete;
  Unique(Unique&& o) noexcept : handle_(std::exchange(o.handle_, T{})), destroy_(std::move(o.destroy_)) {}
  Unique& operator=(Unique&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = std::exchange(o.handle_, T{});
      destroy_ = std::move(o.destroy_);
    }
    return *this;
  }
  ~Unique() { reset(); }

  void reset() {
    if (handle_ != T{} && destroy_) destroy_(handle_);
    handle_ = T{};
  }
  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != T{}; }

 private:
  T handle_{};
  std::function<void(T)> destroy_;
};

}  // namespace fg::vk
