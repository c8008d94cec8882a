// Text from outside on its way into messages and writers: UTF-8 checks and bounded quoting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/name.hpp"
#include "framegraph/core/text.hpp"

namespace fg {
namespace {
namespace text_test {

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

// Ids are handed out across the table's chunks (64, 128, 256, ... names each), from several
// threads at once while other threads read names already interned: every name reads back as
// itself, and one name gets one id wherever it was interned.
TEST(Text, SymbolsFromManyThreadsReadBackAcrossTheTablesChunks) {
  const Symbol known = "symbol-test-known";
  constexpr int kThreads = 4;
  constexpr int kNames = 700;  // 2100 new names (350 shared, 350 per thread): past the first five chunks
  std::vector<std::vector<Symbol>> made(kThreads);
  std::vector<int> misread(kThreads, 0);
  {
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        for (int i = 0; i < kNames; ++i) {
          // Half the names are shared by every thread, half are the thread's own.
          const std::string name = i % 2 ? "symbol-test-" + std::to_string(t) + "-" + std::to_string(i)
                                         : "symbol-test-shared-" + std::to_string(i);
          made[static_cast<std::size_t>(t)].emplace_back(name);
          if (known.str() != "symbol-test-known" || made[static_cast<std::size_t>(t)].back().str() != name)
            ++misread[static_cast<std::size_t>(t)];
        }
      });
    for (auto& th : threads) th.join();
  }
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(misread[static_cast<std::size_t>(t)], 0) << "thread " << t;
    for (int i = 0; i < kNames; ++i) {
      const Symbol& s = made[static_cast<std::size_t>(t)][static_cast<std::size_t>(i)];
      const std::string name = i % 2 ? "symbol-test-" + std::to_string(t) + "-" + std::to_string(i)
                                     : "symbol-test-shared-" + std::to_string(i);
      ASSERT_EQ(s.str(), name);
      ASSERT_EQ(s, Symbol(name));
      if (i % 2 == 0) {
        ASSERT_EQ(s, made[0][static_cast<std::size_t>(i)]);
      }
      if (i > 0) {
        ASSERT_FALSE(s == made[static_cast<std::size_t>(t)][static_cast<std::size_t>(i - 1)]);
      }
    }
  }
  EXPECT_EQ(&known.str(), &Symbol("symbol-test-known").str());
}

// Names of every length around the inline limit (15 bytes) behave like std::string.
TEST(Text, NamesHoldEveryLengthAndCompareLikeStrings) {
  std::vector<std::string> texts;
  for (std::size_t n = 0; n <= 40; ++n) {
    std::string t(n, 'x');
    for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<char>('a' + (i * 7 + n) % 26);
    texts.push_back(t);
  }
  for (const auto& t : texts) {
    const Name n = t;
    EXPECT_EQ(n.size(), t.size());
    EXPECT_EQ(n.empty(), t.empty());
    EXPECT_EQ(n.view(), t);
    EXPECT_EQ(std::string(n.c_str()), t);  // NUL terminated, inline at 15 bytes too
    EXPECT_EQ(n.str(), t);
    for (const auto& u : texts) {
      const Name m = u;
      EXPECT_EQ(n == m, t == u) << t << " / " << u;
      if (t == u) {
        EXPECT_EQ(std::hash<Name>{}(n), std::hash<Name>{}(m));
      } else {
        EXPECT_NE(n.hash(), m.hash()) << t << " / " << u;  // no collision among these
      }
      EXPECT_EQ(n < m, t < u) << t << " / " << u;
      EXPECT_EQ(n == u, t == u);
      EXPECT_EQ(n == u.c_str(), t == u);
      // Assigning over every other length, inline or on the heap, in both directions.
      Name a = u;
      a = n;
      EXPECT_EQ(a, t);
      Name b = u;
      b = t;
      EXPECT_EQ(b.view(), t);
      Name c = u;
      c = Name(t);  // moved in
      EXPECT_EQ(c.view(), t);
    }
  }
  EXPECT_EQ(std::string("x:") + Name("abc") + ":" + Name(texts[20]), "x:abc:" + texts[20]);
  EXPECT_EQ(Name::joined("t12", "@prev"), "t12@prev");
  EXPECT_EQ(Name::joined(texts[12], "@prev"), texts[12] + "@prev");  // 17 bytes: on the heap
}

TEST(Text, NamesAssignFromThemselvesAndKeepALongBuffer) {
  Name n = "a_name_longer_than_fifteen";
  const char* buffer = n.data();
  n = "another_long_name";  // shorter: fits in the buffer it has
  EXPECT_EQ(n, "another_long_name");
  EXPECT_EQ(n.data(), buffer);
  n.assign(n.view().substr(8));  // a view of itself, kept in its buffer
  EXPECT_EQ(n, "long_name");
  EXPECT_EQ(n.data(), buffer);
  n.clear();  // keeps the buffer, as a recycled description's names do
  EXPECT_TRUE(n.empty());
  EXPECT_EQ(n.data(), buffer);
  n = "short";
  EXPECT_EQ(n.data(), buffer);
  const Name inline_copy = n;  // a copy of a short name is inline
  EXPECT_NE(inline_copy.data(), buffer);
  EXPECT_EQ(inline_copy, n);
  EXPECT_EQ(n, inline_copy);
  EXPECT_EQ(std::hash<Name>{}(n), std::hash<Name>{}(inline_copy));  // equal names hash alike
  EXPECT_EQ(std::string(n.c_str()), "short");
  n = Name("x_name");
  n.assign(n.view().substr(2));  // a view of itself, inline
  EXPECT_EQ(n, "name");
  const Name& same = n;
  n = same;
  EXPECT_EQ(n, "name");
  Name moved = std::move(n);
  EXPECT_EQ(moved, "name");
  EXPECT_TRUE(n.empty());  // NOLINT(bugprone-use-after-move): a moved-from name is empty
  n.clear();
  EXPECT_EQ(n, "");
}

TEST(Text, NoSuggestionForAWordFarLongerThanEveryCandidate) {
  // Cheap to answer: nothing of this length can be a typo of a short name.
  EXPECT_TRUE(nearest_names(std::string(1 << 20, 'a'), {"hdr", "taa_out"}).empty());
  EXPECT_EQ(nearest_names("hrd", {"hdr", "taa_out"}), std::vector<std::string>{"hdr"});
}

}  // namespace text_test
}  // namespace
}  // namespace fg
