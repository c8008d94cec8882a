#include "framegraph/vk/observer.hpp"

namespace fg::vk {
namespace {
thread_local Observer* t_recording = nullptr;
}  // namespace

Observer* detail::recording_observer() { return t_recording; }

RecordingScope::RecordingScope(Observer* o) : previous_(t_recording) { t_recording = o; }
RecordingScope::~RecordingScope() { t_recording = previous_; }

void dispatch(VkCommandBuffer cmd, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  if (Observer* o = t_recording) o->dispatch(cmd, x, y, z);
  vkCmdDispatch(cmd, x, y, z);
}

}  // namespace fg::vk
