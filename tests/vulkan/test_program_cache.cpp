// The Context's cache of compute programs: what it reuses, what it keeps and what it lets go.
// These programs hold no handles, so no device is needed; test_resize.cpp checks a graph built
// again on a device.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "framegraph/vk/program_cache.hpp"

namespace fg {
namespace {
namespace program_cache_test {

using vk::ProgramCache;
using vk::ProgramKey;
using vk::ProgramObjects;

ProgramKey key(std::uint32_t word, std::vector<std::uint32_t> spec = {}) {
  return ProgramKey{{0x07230203u, word, 3u}, std::move(spec), {0u, 1u}, 16};
}

TEST(ProgramCache, TheSameSourceGivesTheSameProgramWithoutMakingItAgain) {
  ProgramCache cache;
  int made = 0;
  const auto make = [&] {
    ++made;
    return ProgramObjects{};
  };
  const auto a = cache.get(key(1), make);
  const auto b = cache.get(key(1), make);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(made, 1);
  EXPECT_EQ(cache.stats().made, 1u);
  EXPECT_EQ(cache.stats().reused, 1u);
}

TEST(ProgramCache, AnyDifferenceInWhatItIsMadeFromIsAnotherProgram) {
  ProgramCache cache;
  const auto make = [] { return ProgramObjects{}; };
  const auto base = cache.get(key(1), make);
  ProgramKey other_push = key(1);
  other_push.push_bytes = 32;
  ProgramKey other_kinds = key(1);
  other_kinds.kinds = {1u, 0u};
  ProgramKey longer = key(1);
  longer.spirv.push_back(0);
  for (const auto& k : {key(2), key(1, {7u}), other_push, other_kinds, longer})
    EXPECT_NE(cache.get(k, make).get(), base.get());
  EXPECT_EQ(cache.stats().made, 6u);
  EXPECT_EQ(cache.stats().reused, 0u);
}

TEST(ProgramCache, KeepsTheMostRecentIdleProgramsAndEveryOneInUse) {
  // Idle programs beyond the most recent two go when the next program is made.
  ProgramCache cache(2);
  const auto make = [] { return ProgramObjects{}; };
  const auto held = cache.get(key(100), make);  // in use throughout: never let go
  std::weak_ptr<const ProgramObjects> first = cache.get(key(1), make);
  std::weak_ptr<const ProgramObjects> second = cache.get(key(2), make);
  cache.get(key(1), make);  // 1 is now more recent than 2
  std::weak_ptr<const ProgramObjects> third = cache.get(key(3), make);
  EXPECT_FALSE(second.expired()) << "three idle, but none made since the third went idle";
  cache.get(key(4), make);
  // Idle when 4 was made, most recent first: 3, 1, 2. Two are kept, so 2 went.
  EXPECT_TRUE(second.expired());
  EXPECT_FALSE(first.expired());
  EXPECT_FALSE(third.expired());
  EXPECT_EQ(cache.stats().held, 4u);  // 100 (in use), 4, 3 and 1
  for (std::uint32_t w = 10; w < 20; ++w) cache.get(key(w), make);
  EXPECT_EQ(cache.stats().held, 4u);
  EXPECT_TRUE(first.expired());
  EXPECT_EQ(cache.get(key(100), make).get(), held.get());
}

TEST(ProgramCache, AProgramThatFailsToBuildIsNotKept) {
  ProgramCache cache;
  EXPECT_THROW(cache.get(key(1), []() -> ProgramObjects { throw std::runtime_error("no pipeline"); }),
               std::runtime_error);
  EXPECT_EQ(cache.stats().held, 0u);
  int made = 0;
  cache.get(key(1), [&] {
    ++made;
    return ProgramObjects{};
  });
  EXPECT_EQ(made, 1);
}

TEST(ProgramCache, ClearLetsGoOfIdleProgramsAndLeavesThoseInUseToTheirHolders) {
  ProgramCache cache;
  const auto make = [] { return ProgramObjects{}; };
  const auto in_use = cache.get(key(1), make);
  std::weak_ptr<const ProgramObjects> idle = cache.get(key(2), make);
  cache.clear();
  EXPECT_TRUE(idle.expired());
  EXPECT_EQ(in_use.use_count(), 1);
  EXPECT_EQ(cache.stats().held, 0u);
}

}  // namespace program_cache_test
}  // namespace
}  // namespace fg
