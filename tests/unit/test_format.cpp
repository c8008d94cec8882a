#include <gtest/gtest.h>

#include "framegraph/core/format.hpp"

namespace fg {
namespace {
namespace format_test {

TEST(Format, NamesRoundTripAndSizesMatchTheTexelLayout) {
  for (Format f : all_formats()) {
    auto parsed = parse_format(to_string(f));
    ASSERT_TRUE(parsed.has_value()) << to_string(f);
    EXPECT_EQ(*parsed, f);
    EXPECT_GT(texel_bytes(f), 0u) << to_string(f);
  }
  EXPECT_EQ(texel_bytes(Format::rgba16f), 8u);
  EXPECT_EQ(texel_bytes(Format::rgba32f), 16u);
  EXPECT_EQ(texel_bytes(Format::r8), 1u);
  EXPECT_TRUE(is_depth(Format::d32f));
  EXPECT_FALSE(is_depth(Format::r32f));
  EXPECT_FALSE(supports_storage(Format::d32f));
  EXPECT_FALSE(parse_format("rgba16").has_value());
}

}  // namespace format_test
}  // namespace
}  // namespace fg
