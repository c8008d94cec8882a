#include "framegraph/yaml/expect_rules.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "framegraph/core/read.hpp"
#include "framegraph/core/text.hpp"
#include "framegraph/yaml/tree.hpp"

namespace fg::yaml {
namespace {

constexpr std::size_t kMaxRulesFileBytes = 1u << 20;
constexpr const char* kTooLargeHint = "an expectations file is a few hundred lines at most; is this the right file?";

struct RuleShape {
  const char* name;
  int names;  ///< pass/resource names it takes (0: a size)
  const char* usage;
};
constexpr RuleShape kRules[] = {
    {"runs_before", 2, "runs_before: [FIRST_PASS, SECOND_PASS]"},
    {"culled", 1, "culled: PASS"},
    {"live", 1, "live: PASS"},
    {"share_memory", 2, "share_memory: [RESOURCE, RESOURCE]"},
    {"never_share_memory", 2, "never_share_memory: [RESOURCE, RESOURCE]"},
    {"memory_at_most", 0, "memory_at_most: 256 MiB"},
    {"no_barrier_between", 3, "no_barrier_between: [FIRST_PASS, SECOND_PASS, RESOURCE]"},
    {"two_copies", 1, "two_copies: HISTORY_RESOURCE"},
    {"conditional", -1, "conditional: [PASS, ...]"},
    {"every_frame", -1, "every_frame: [PASS, ...]"},
    {"cached_untouched_when_fresh", 1, "cached_untouched_when_fresh: CACHED_RESOURCE"},
};

// "123", "64 MiB", "1.5 GiB" -> bytes; false when malformed or beyond 2^63.
bool parse_bytes(const std::string& text, std::uint64_t& out) {
  std::string s = text;
  double scale = 1;
  for (const auto& [suffix, mult] : {std::pair{"GiB", 1024.0 * 1024 * 1024}, std::pair{"MiB", 1024.0 * 1024},
                                     std::pair{"KiB", 1024.0}, std::pair{"B", 1.0}})
    if (s.size() > std::strlen(suffix) && s.ends_with(suffix)) {
      s.resize(s.size() - std::strlen(suffix));
      scale = mult;
      break;
    }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !(v >= 0) || v * scale > 9.2e18) return false;
  out = static_cast<std::uint64_t>(std::llround(v * scale));
  return true;
}

std::string names_text(int n) { return std::to_string(n) + (n == 1 ? " name" : " names"); }

// What a node that should be a name is instead, for messages.
std::string not_a_name(const detail::Node& n) {
  if (n.is_sequence()) return "a list";
  if (n.is_map()) return "a map";
  return "empty";
}

// The pass and resource names a rule takes, into `rule.args` and `rule.text`; false with one
// error saying what is wrong (how many names, which one is not a name, a name given twice).
bool names_of(const RuleShape& shape, const detail::Node& value, ExpectRule& rule, Diagnostics& diags) {
  const std::string usage = std::string("write `") + shape.usage + "`";
  std::vector<const detail::Node*> items;
  if (value.is_sequence()) {
    for (const auto& a : value.items) items.push_back(a.get());
  } else if (!value.is_map()) {
    items.push_back(&value);
  }
  // names < 0: one or more, each checked alone (a list of passes).
  const bool wrong_count = shape.names < 0 ? items.empty() : static_cast<int>(items.size()) != shape.names;
  if (value.is_map() || wrong_count) {
    diags.error(value.loc,
                std::string(shape.name) + " takes " + (shape.names < 0 ? "one or more names" : names_text(shape.names)) +
                    ", got " + (value.is_map() ? std::string("a map") : std::to_string(items.size())),
                usage);
    return false;
  }
  std::vector<std::string> args;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const detail::Node& a = *items[i];
    if (!a.is_scalar() || a.value.empty()) {
      const std::string which =
          items.size() == 1 ? "its name" : "name " + std::to_string(i + 1) + " of " + std::to_string(items.size());
      diags.error(a.loc,
                  std::string(shape.name) + ": " + which + " is " + not_a_name(a) + ", not a pass or resource name",
                  usage);
      return false;
    }
    args.push_back(a.value);
  }
  // The first two names of every rule that takes two or more are of one kind (passes, or resources).
  if (shape.names < 0) {
    for (std::size_t i = 1; i < args.size(); ++i)
      if (std::find(args.begin(), args.begin() + static_cast<std::ptrdiff_t>(i), args[i]) !=
          args.begin() + static_cast<std::ptrdiff_t>(i)) {
        diags.error(items[i]->loc, std::string(shape.name) + " names " + quote(args[i]) + " twice",
                    "name each pass once: " + usage);
        return false;
      }
  } else if (args.size() >= 2 && args[0] == args[1]) {
    diags.error(items[1]->loc, std::string(shape.name) + " names " + quote(args[0]) + " twice",
                "it compares two different ones: " + usage);
    return false;
  }
  std::string joined;
  for (const auto& a : args) joined += (joined.empty() ? "" : ", ") + a;
  rule.text = std::string(shape.name) + ": " + (args.size() == 1 ? joined : "[" + joined + "]");
  rule.args = std::move(args);
  return true;
}

void too_large(const std::string& file, Diagnostics& diags) {
  diags.error({file, 0, 0},
              "the expectations file is larger than the limit of " + std::to_string(kMaxRulesFileBytes) + " bytes",
              kTooLargeHint);
}

// `before`: the error count before the text was parsed, so a duplicate key the parser reported
// fails the file too.
std::optional<std::vector<ExpectRule>> load(const detail::Node& root, const std::string& file, int before,
                                            Diagnostics& diags) {
  const detail::Node* list = root.is_map() ? root.get("expect") : nullptr;
  if (!list || !list->is_sequence()) {
    diags.error(root.loc.known() ? root.loc : SourceLoc{file, 1, 1}, "an expectations file is a map with an `expect:` list",
                "write `expect:` and under it one `- rule: ...` per line");
    return std::nullopt;
  }
  for (const auto& [key, value] : root.entries)
    if (key->value != "expect")
      diags.error(key->loc, "unknown key " + quote(key->value) + " in an expectations file", "only `expect:` is read");
  if (list->items.empty())
    diags.error(list->loc, "the `expect:` list is empty, so it checks nothing",
                "write one `- rule: ...` per line under `expect:`");
  std::vector<std::string> names;
  for (const auto& r : kRules) names.emplace_back(r.name);
  std::vector<ExpectRule> rules;
  for (const auto& item : list->items) {
    if (!item->is_map() || item->entries.size() != 1) {
      diags.error(item->loc, "each expectation is one `rule: arguments` entry", "for example `- runs_before: [a, b]`");
      continue;
    }
    const auto& [key, value] = item->entries.front();
    const RuleShape* shape = nullptr;
    for (const auto& r : kRules)
      if (key->value == r.name) shape = &r;
    if (!shape) {
      diags.error(key->loc, "unknown expectation " + quote(key->value), suggest(key->value, names, "expectations"));
      continue;
    }
    ExpectRule rule;
    rule.kind = shape->name;
    rule.loc = key->loc;
    if (shape->names == 0) {
      if (!value->is_scalar() || !parse_bytes(value->value, rule.bytes)) {
        diags.error(value->loc, std::string(shape->name) + " takes a size in bytes, or with KiB, MiB or GiB",
                    std::string("write `") + shape->usage + "`");
        continue;
      }
      rule.text = std::string(shape->name) + ": " + value->value;
    } else if (!names_of(*shape, *value, rule, diags)) {
      continue;
    }
    rules.push_back(std::move(rule));
  }
  if (diags.error_count() > before) return std::nullopt;
  return rules;
}

}  // namespace

std::optional<std::vector<ExpectRule>> load_expect_rules_string(const std::string& text, const std::string& filename,
                                                                Diagnostics& diags) {
  if (text.size() > kMaxRulesFileBytes) {
    too_large(filename, diags);
    return std::nullopt;
  }
  const int before = diags.error_count();
  auto root = detail::parse(text, filename, {32, 100000, "an expectations file starts with `expect:`"}, diags);
  if (!root) return std::nullopt;
  return load(*root, filename, before, diags);
}

std::optional<std::vector<ExpectRule>> load_expect_rules_file(const std::string& path, Diagnostics& diags) {
  const auto text = read_bounded(path, {kMaxRulesFileBytes, "expectations file", kTooLargeHint}, diags);
  if (!text) return std::nullopt;
  return load_expect_rules_string(*text, path, diags);
}

expect::Result check_rule(const CompiledGraph& plan, const ExpectRule& rule) {
  const auto& a = rule.args;
  if (rule.kind == "runs_before") return expect::runs_before(plan, a[0], a[1]);
  if (rule.kind == "culled") return expect::culled(plan, a[0]);
  if (rule.kind == "live") return expect::live(plan, a[0]);
  if (rule.kind == "share_memory") return expect::share_memory(plan, a[0], a[1]);
  if (rule.kind == "never_share_memory") return expect::never_share_memory(plan, a[0], a[1]);
  if (rule.kind == "memory_at_most") return expect::memory_at_most(plan, rule.bytes);
  if (rule.kind == "no_barrier_between") return expect::no_barrier_between(plan, a[0], a[1], a[2]);
  if (rule.kind == "two_copies") return expect::two_copies(plan, a[0]);
  if (rule.kind == "conditional" || rule.kind == "every_frame") {
    for (const auto& pass : a)
      if (auto r = rule.kind == "conditional" ? expect::conditional(plan, pass) : expect::every_frame(plan, pass); !r)
        return r;
    return {};
  }
  if (rule.kind == "cached_untouched_when_fresh") return expect::cached_untouched_when_fresh(plan, a[0]);
  return {false, "unknown expectation " + quote(rule.kind)};
}

}  // namespace fg::yaml
