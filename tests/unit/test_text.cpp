// Text from outside on its way into messages and writers: UTF-8 checks and bounded quoting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/text.hpp"

namespace fg {
namespace {

using ::testing::HasSubstr;

TEST(Text, Utf8WellFormedAndNot) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("taa_out"));
  EXPECT_TRUE(valid_utf8("r\xC3\xA9sum\xC3\xA9"));           // é
  EXPECT_TRUE(valid_utf8("\xE2\x82\xAC \xF0\x9F\x98\x80"));  // € and an emoji
  std::size_t at = 99;
  EXPECT_FALSE(valid_utf8("ab\xFF", &at));
  EXPECT_EQ(at, 2u);
  EXPECT_FALSE(valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(valid_utf8("\xE0\x80\xAF"));      // overlong, 3 bytes
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(valid_utf8("\xE2\x82"));          // cut short
  EXPECT_FALSE(valid_utf8("\x80"));              // a lone continuation byte
}

TEST(Text, PrintableEscapesWhatIsNotText) {
  EXPECT_EQ(printable("ab\xFF"
                      "c"),
            "ab\\xFFc");
  EXPECT_EQ(printable("a\x01z"), "a\\x01z");
  EXPECT_EQ(printable("r\xC3\xA9"), "r\xC3\xA9");
  EXPECT_TRUE(valid_utf8(printable("\xC0\xAF\xED\xA0\x80")));
}

TEST(Text, QuoteCutsLongValuesAtACharacterBoundary) {
  EXPECT_EQ(quote("hdr"), "'hdr'");
  const std::string long_value(1 << 20, 'x');
  const std::string q = quote(long_value);
  EXPECT_LT(q.size(), kMaxQuotedBytes + 32);
  EXPECT_THAT(q, HasSubstr("(1048576 bytes)"));
  std::string accents;
  for (int i = 0; i < 100; ++i) accents += "\xC3\xA9";  // 200 bytes of 2-byte characters
  EXPECT_TRUE(valid_utf8(quote(accents))) << quote(accents);
}

TEST(Text, DiagnosticsKeepValidUtf8OfBoundedLength) {
  Diagnostics d;
  d.error({"f\xFF.yaml", 1, 1}, "bad \xFF value " + std::string(100000, 'y'), "hint \xC0");
  const auto& e = d.items().front();
  EXPECT_TRUE(valid_utf8(e.message));
  EXPECT_TRUE(valid_utf8(e.hint));
  EXPECT_TRUE(valid_utf8(e.loc.file.str()));
  EXPECT_LT(e.message.size(), 5000u);
  EXPECT_THAT(e.message, HasSubstr("\\xFF"));
}

TEST(Text, SymbolsAreInternedNames) {
  const Symbol a = std::string("graphs/") + "default.yaml";
  const Symbol b = "graphs/default.yaml";
  const Symbol c = "graphs/taa_only.yaml";
  EXPECT_EQ(&a.str(), &b.str());  // one copy of each name, shared by every location in the file
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a == c);
  EXPECT_EQ(a, "graphs/default.yaml");
  EXPECT_EQ(c.str(), "graphs/taa_only.yaml");
  EXPECT_TRUE(Symbol().empty());
  EXPECT_TRUE(Symbol("").empty());
  EXPECT_EQ(Symbol().str(), "");
  const SourceLoc loc{"graphs/default.yaml", 3, 5};
  Diagnostic d{Severity::error, loc, "m", ""};
  EXPECT_EQ(format_diagnostic(d), "graphs/default.yaml:3:5: error: m");
}

TEST(Text, NoSuggestionForAWordFarLongerThanEveryCandidate) {
  // Cheap to answer: nothing of this length can be a typo of a short name.
  EXPECT_TRUE(nearest_names(std::string(1 << 20, 'a'), {"hdr", "taa_out"}).empty());
  EXPECT_EQ(nearest_names("hrd", {"hdr", "taa_out"}), std::vector<std::string>{"hdr"});
}

}  // namespace
}  // namespace fg
