// The YAML loader's diagnostics: one test per kind of error, each checking the file, line and
// column it points at and that the message or hint tells the author what to do. Every YAML text
// starts on line 1 right after `R"(`, so the line numbers in the comments are the file's.
//
// Each text goes through the same path as `fg plan`: load, then compile the partial graph, so
// errors the core finds (undefined resources, cycles, duplicate passes) come out in the same run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "unit_util.hpp"

namespace fg {
namespace {
namespace yaml_diagnostics_test {

using test::registry;

using ::testing::HasSubstr;

constexpr const char* kFile = "pipeline.yaml";

struct LoadRun {
  Diagnostics diags;
  std::optional<GraphDesc> graph;
  bool compiled = false;
};

// Loads `text` as tools/fg/commands.cpp run_plan does: a graph with load errors is still
// compiled, so one run reports the core's errors too.
LoadRun load_and_compile(const std::string& text, const yaml::LoadLimits& limits = {}) {
  LoadRun r;
  GraphDesc partial;
  r.graph = yaml::load_graph_string(text, kFile, registry(), r.diags, limits, &partial);
  if (r.graph || !partial.passes.empty() || !partial.resources.empty()) {
    CompileOptions opts;
    compile(r.graph ? *r.graph : partial, opts, r.diags);
    r.compiled = true;
  }
  return r;
}

// The first error whose message contains `needle`, or nullptr.
const Diagnostic* find_error(const Diagnostics& d, std::string_view needle) {
  for (const auto& x : d.items())
    if (x.severity == Severity::error && x.message.find(needle) != std::string::npos) return &x;
  return nullptr;
}

// An error containing `needle` exists and points at kFile:line:column.
::testing::AssertionResult ErrorAt(const Diagnostics& d, std::string_view needle, int line, int column,
                                   const std::string& file = kFile) {
  const Diagnostic* e = find_error(d, needle);
  if (!e) return ::testing::AssertionFailure() << "no error containing \"" << needle << "\"; got:\n" << d.format();
  if (e->loc.file != file || e->loc.line != line || e->loc.column != column) {
    return ::testing::AssertionFailure() << "error \"" << e->message << "\" is at " << e->loc.file << ":" << e->loc.line
                                         << ":" << e->loc.column << ", expected " << file << ":" << line << ":"
                                         << column << "; all diagnostics:\n"
                                         << d.format();
  }
  return ::testing::AssertionSuccess();
}

// The hint of the error containing `needle` (empty when there is none).
std::string hint_of(const Diagnostics& d, std::string_view needle) {
  const Diagnostic* e = find_error(d, needle);
  return e ? e->hint : std::string();
}

// ---------------------------------------------------------------------------------------------
// Pass schemas: types, params, slots.

TEST(YamlDiagnostics, UnknownPassTypeSuggestsTheNearestType) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  depth: { format: d32f }
  normal: { format: rgba16f }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo }
  - name: ssr
    type: ssr.hix
    inputs: { depth: depth, normal: normal }
    outputs: { hit: hit }
outputs: [ hit ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "unknown type 'ssr.hix'", 10, 11));
  EXPECT_THAT(hint_of(r.diags, "unknown type"), HasSubstr("did you mean 'ssr.hiz'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, UnknownParamSuggestsOrListsTheValidParams) {
  // A typo gets "did you mean"; a name close to nothing gets the whole list.
  const auto typo = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { exposur: 1.0 }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(typo.diags, "has no param 'exposur'", 7, 15));
  EXPECT_THAT(hint_of(typo.diags, "has no param"), HasSubstr("'exposure'"));
  EXPECT_EQ(typo.diags.error_count(), 1) << typo.diags.format();

  const auto far = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params:
      operator: aces
      gain: 2
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(far.diags, "has no param 'gain'", 9, 7));
  const std::string hint = hint_of(far.diags, "has no param");
  EXPECT_THAT(hint, HasSubstr("'operator'"));
  EXPECT_THAT(hint, HasSubstr("'exposure'"));
  EXPECT_EQ(far.diags.error_count(), 1) << far.diags.format();
}

// One name per idea: ssr.hiz's max_iterations is max_steps, as ssr.linear's is; the old name is
// refused at its key, with a hint naming the new.
TEST(YamlDiagnostics, ARenamedParamIsRefusedNamingItsNewName) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  depth: { format: d32f, imported: true }
  normal: { format: rgba16f, imported: true }
  hiz: { format: r32f, mips: full }
passes:
  - name: pyramid
    type: hiz.build
    inputs: { depth: depth }
    outputs: { hiz: hiz }
  - name: ssr
    type: ssr.hiz
    params: { max_iterations: 32 }
    inputs: { depth: depth, normal: normal, hiz: hiz }
    outputs: { hit: hit }
outputs: [ hit ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "has no param 'max_iterations'", 13, 15)) << r.diags.format();
  EXPECT_THAT(hint_of(r.diags, "has no param"), HasSubstr("'max_iterations' was renamed 'max_steps'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, WrongParamTypeNamesExpectedAndActualKinds) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { exposure: bright }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "param 'exposure' of pass 'tonemap' expects a number, got a string", 7, 25));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();

  // A float where an integer is expected is not silently truncated.
  const auto f = load_and_compile(R"(framegraph: 1
resources:
  depth: { format: d32f }
  normal: { format: rgba16f }
passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo }
  - name: ssr
    type: ssr.linear
    params: { max_steps: 12.5 }
    inputs: { depth: depth, normal: normal }
    outputs: { hit: hit }
outputs: [ hit ]
)");
  EXPECT_TRUE(ErrorAt(f.diags, "param 'max_steps' of pass 'ssr' expects an integer, got a number", 11, 26));
  EXPECT_EQ(f.diags.error_count(), 1) << f.diags.format();
}

TEST(YamlDiagnostics, ParamOutOfRangeStatesTheRange) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { exposure: 20 }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "param 'exposure' of pass 'tonemap' is 20, outside [-16, 16]", 7, 25));
  EXPECT_THAT(hint_of(r.diags, "outside"), HasSubstr("[-16, 16]"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, BadEnumValueListsTheChoices) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { operator: filmic }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "param 'operator' of pass 'tonemap' has no value 'filmic'", 7, 25));
  const std::string hint = hint_of(r.diags, "has no value");
  for (const char* choice : {"aces", "reinhard", "hable", "clamp"}) EXPECT_THAT(hint, HasSubstr(choice));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();

  // A near miss is suggested.
  const auto near = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { operator: reinhart }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(near.diags, "has no value 'reinhart'", 7, 25));
  EXPECT_THAT(hint_of(near.diags, "has no value"), HasSubstr("did you mean 'reinhard'"));
}

TEST(YamlDiagnostics, SlotFormatMismatchNamesAcceptedFormats) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba8, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags,
                      "slot 'color' of pass 'tonemap' (tonemap) takes rgba16f, rgba32f, r11g11b10f, but 'hdr' is rgba8",
                      7, 22));
  EXPECT_THAT(hint_of(r.diags, "slot 'color'"), HasSubstr("'hdr'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, MissingRequiredInputSlotNamesTheSlot) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
  taa_out: { format: rgba16f, history: true }
passes:
  - name: taa
    type: taa
    inputs: { color: hdr }
    outputs: { color: taa_out }
outputs: [ taa_out ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'taa' (taa) needs input slot 'history'", 6, 5));
  EXPECT_THAT(hint_of(r.diags, "needs input slot"), HasSubstr("history:"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, HistorySlotBoundToThisFramesValue) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
  taa_out: { format: rgba16f, history: true }
passes:
  - name: taa
    type: taa
    inputs: { color: hdr, history: taa_out }
    outputs: { color: taa_out }
outputs: [ taa_out ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "slot 'history' of pass 'taa' reads last frame's value", 8, 36));
  EXPECT_THAT(hint_of(r.diags, "slot 'history'"), HasSubstr("'taa_out@prev'"));
  // One mistake, one error: the placeholder pass must not add layout or read-before-write errors.
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

// ---------------------------------------------------------------------------------------------
// Resources and references, found by the core on the partial graph.

TEST(YamlDiagnostics, UndefinedResourceSuggestsTheNearestName) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hrd }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'tonemap' reads undefined resource 'hrd'", 7, 22));
  EXPECT_THAT(hint_of(r.diags, "undefined resource"), HasSubstr("did you mean 'hdr'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, PrevOfANonHistoryResource) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
  taa_out: { format: rgba16f }
passes:
  - name: taa
    type: taa
    inputs: { color: hdr, history: taa_out@prev }
    outputs: { color: taa_out }
outputs: [ taa_out ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "reads 'taa_out@prev', but 'taa_out' is not a history resource", 8, 36));
  EXPECT_THAT(hint_of(r.diags, "not a history resource"), HasSubstr("history: true"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, HistoryDeeperThanTheMaximumIsRefusedAtItsRead) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  x: { format: rgba16f, history: true }
  out: { format: rgba16f }
passes:
  - name: make
    writes: { x: storage }
  - name: look_back
    reads: { x: sampled, x@prev4: sampled }
    writes: { out: storage }
outputs: [ out ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'look_back' reads 'x@prev4', 4 frames back; history keeps 3 at most", 9, 26))
      << r.diags.format();
  EXPECT_THAT(hint_of(r.diags, "frames back"), HasSubstr("'x@prev3'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, HistoryAsDeepAsTheMaximumLoads) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  x: { format: rgba16f, history: true }
  out: { format: rgba16f }
passes:
  - name: make
    writes: { x: storage }
  - name: look_back
    reads: { x: sampled, x@prev2: sampled, x@prev3: sampled }
    writes: { out: storage }
outputs: [ out ]
)");
  EXPECT_FALSE(r.diags.has_errors()) << r.diags.format();
}

TEST(YamlDiagnostics, UnknownFormatSuggestsTheNearestFormat) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "unknown format 'rgba16' for resource 'hdr'", 3, 18));
  EXPECT_THAT(hint_of(r.diags, "unknown format"), HasSubstr("'rgba16f'"));
  // The resource does have a format, misspelt: no second "has no format" error.
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, UnknownFormatInShorthandIsNotReportedAsUndefined) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: rgba16
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "unknown format 'rgba16' for resource 'hdr'", 3, 8));
  EXPECT_THAT(hint_of(r.diags, "unknown format"), HasSubstr("'rgba16f'"));
  // `hdr` is declared (with a bad format): it is not "undefined".
  EXPECT_EQ(find_error(r.diags, "undefined resource 'hdr'"), nullptr) << r.diags.format();
}

// ---------------------------------------------------------------------------------------------
// Duplicate keys: yaml-cpp keeps one silently; the loader reports them wherever they are.

TEST(YamlDiagnostics, DuplicateKeyAtTopLevel) {
  const auto r = load_and_compile(R"(framegraph: 1
size: [320, 180]
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
size: [640, 360]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "duplicate key 'size' (first at line 2)", 11, 1));
  EXPECT_THAT(hint_of(r.diags, "duplicate key"), HasSubstr("remove or rename"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, DuplicateKeyInsideResources) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
  hdr: { format: rgba32f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "duplicate key 'hdr' (first at line 3)", 4, 3));
}

TEST(YamlDiagnostics, DuplicateResourceKeyIsReportedOnce) {
  // tree.hpp: "the first value is kept". The loader walks every entry, so the core sees the
  // resource twice and reports "declared twice" about the same mistake.
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
  hdr: { format: rgba32f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, DuplicateKeyInsideAPass) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    type: taa
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "duplicate key 'type' (first at line 6)", 8, 5));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();

  // Inside a pass's flow maps too.
  const auto inner = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { exposure: 1, operator: aces, exposure: 2 }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(inner.diags, "duplicate key 'exposure' (first at line 7)", 7, 44));
}

TEST(YamlDiagnostics, DuplicateParamKeepsTheFirstValue) {
  // tree.hpp promises the first value is kept. With the second out of range, keeping the first
  // means the duplicate is the only error.
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    params: { exposure: 1, exposure: 99 }
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "duplicate key 'exposure'", 7, 28));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

// ---------------------------------------------------------------------------------------------
// Graph structure.

TEST(YamlDiagnostics, CycleNamesThePasses) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  a: { format: rgba16f }
  b: { format: rgba16f }
passes:
  - name: first
    reads: { b: sampled }
    writes: { a: storage }
  - name: second
    reads: { a: sampled }
    writes: { b: storage }
outputs: [ b ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "dependency cycle: 'first' -> 'second' -> 'first'", 6, 5));
  EXPECT_THAT(hint_of(r.diags, "dependency cycle"), HasSubstr("@prev"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, DuplicatePassNamePointsAtTheSecond) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr2 }
outputs: [ ldr, ldr2 ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "pass 'tonemap' is declared twice (first declared at line 5)", 9, 5));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

// ---------------------------------------------------------------------------------------------
// The file as a whole.

constexpr const char* kValidBody = R"(resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

TEST(YamlDiagnostics, ValidBodyHasNoErrors) {
  // The control for the schema-version tests below.
  const auto r = load_and_compile(std::string("framegraph: 1\n") + kValidBody);
  EXPECT_TRUE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 0) << r.diags.format();
}

TEST(YamlDiagnostics, UnsupportedSchemaVersionNamesVersionOne) {
  const auto r = load_and_compile(std::string("framegraph: 2\n") + kValidBody);
  EXPECT_TRUE(ErrorAt(r.diags, "schema version 2 is not supported", 1, 13));
  EXPECT_THAT(hint_of(r.diags, "schema version"), HasSubstr("version 1"));
  EXPECT_FALSE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, MissingSchemaVersion) {
  const auto r = load_and_compile(kValidBody);
  EXPECT_TRUE(ErrorAt(r.diags, "missing the schema version", 1, 1));
  EXPECT_THAT(hint_of(r.diags, "schema version"), HasSubstr("framegraph: 1"));
  EXPECT_FALSE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, SchemaVersionThatIsNotANumber) {
  const auto word = load_and_compile(std::string("framegraph: one\n") + kValidBody);
  EXPECT_TRUE(ErrorAt(word.diags, "framegraph must be an integer", 1, 13));
  EXPECT_FALSE(word.graph.has_value());

  const auto quoted = load_and_compile(std::string("framegraph: \"1\"\n") + kValidBody);
  EXPECT_TRUE(ErrorAt(quoted.diags, "the schema version must be a number", 1, 13));

  // A list or an empty value is no version either; neither may load as if it were version 1.
  const auto list = load_and_compile(std::string("framegraph: [1]\n") + kValidBody);
  EXPECT_FALSE(list.graph.has_value()) << "`framegraph: [1]` was accepted";
  EXPECT_EQ(list.diags.error_count(), 1) << list.diags.format();
  for (const auto& d : list.diags.items()) EXPECT_EQ(d.loc.line, 1) << format_diagnostic(d);

  const auto empty = load_and_compile(std::string("framegraph:\n") + kValidBody);
  EXPECT_FALSE(empty.graph.has_value()) << "`framegraph:` with no value was accepted";
  EXPECT_EQ(empty.diags.error_count(), 1) << empty.diags.format();
  for (const auto& d : empty.diags.items()) EXPECT_EQ(d.loc.line, 1) << format_diagnostic(d);
}

TEST(YamlDiagnostics, UnknownTopLevelKeySuggestsTheNearestKey) {
  const auto r = load_and_compile(std::string("framegraph: 1\nsise: [320, 180]\n") + kValidBody);
  EXPECT_TRUE(ErrorAt(r.diags, "unknown key 'sise' in the pipeline", 2, 1));
  EXPECT_THAT(hint_of(r.diags, "unknown key"), HasSubstr("did you mean 'size'"));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, SyntaxErrorAtTheParseErrorPosition) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  hdr: format: rgba16f
passes: []
outputs: [ hdr ]
)");
  // The second `:` on line 3 is where the map value becomes illegal.
  EXPECT_TRUE(ErrorAt(r.diags, "YAML syntax error", 3, 14));
  EXPECT_THAT(find_error(r.diags, "YAML syntax error")->message, HasSubstr("illegal map value"));
  EXPECT_FALSE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();

  const auto indent = load_and_compile(R"(framegraph: 1
resources:
  hdr: { format: rgba16f }
   ldr: { format: rgba8 }
)");
  EXPECT_TRUE(ErrorAt(indent.diags, "YAML syntax error", 4, 4));
  EXPECT_EQ(indent.diags.error_count(), 1) << indent.diags.format();
}

TEST(YamlDiagnostics, UnterminatedQuoteIsASyntaxError) {
  // Without the closing quote the rest of the file would become part of the pass name.
  const auto r = load_and_compile(R"(framegraph: 1
passes:
  - name: "tonemap
    type: tonemap
outputs: [ ldr ]
)");
  EXPECT_NE(find_error(r.diags, "YAML syntax error"), nullptr) << r.diags.format();
  EXPECT_FALSE(r.graph.has_value());
}

TEST(YamlDiagnostics, DeepNestingIsRejectedQuickly) {
  const std::string text = "framegraph: " + std::string(10000, '[') + std::string(10000, ']') + "\n";
  const auto r = load_and_compile(text);
  // Depth 1 is the root map, so the 64th `[` (column 13 + 63) is the first too many: the error's
  // place shows the loader stopped there, not after the other 9936 (no test times it: a time
  // asserted fails on a loaded machine).
  EXPECT_TRUE(ErrorAt(r.diags, "nesting deeper than 64 levels", 1, 76));
  EXPECT_FALSE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, DeepNestingBeyondTheParsersOwnLimitDoesNotCrash) {
  // With the loader's limit raised, yaml-cpp's depth guard is the one that stops it.
  yaml::LoadLimits limits;
  limits.max_depth = 1 << 20;
  const std::string text = std::string(10000, '[') + std::string(10000, ']') + "\n";
  const auto r = load_and_compile(text, limits);
  ASSERT_EQ(r.diags.error_count(), 1) << r.diags.format();
  const Diagnostic& d = r.diags.items().front();
  EXPECT_THAT(d.message, HasSubstr("nesting too deep"));
  EXPECT_EQ(d.loc.file, kFile);
  // Everything is on line 1; line 2 is only the end of the input.
  EXPECT_EQ(d.loc.line, 1) << r.diags.format();
  EXPECT_FALSE(r.graph.has_value());
}

TEST(YamlDiagnostics, AliasBombIsRejectedQuickly) {
  // Nine levels of nine aliases: 9^9 nodes once expanded, a handful of bytes on disk.
  std::string text = "framegraph: 1\na: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const std::string prev = std::string("*") + static_cast<char>(c - 1);
    text += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) text += (i ? ", " : "") + prev;
    text += "]\n";
  }
  const auto r = load_and_compile(text);
  // Counting nodes with aliases expanded, the total passes 200000 at the second `*e` of line 7:
  // 74742 nodes before `f`'s items, each `*e` adds 66430. The error there shows the expansion
  // stopped at the limit (all of it is 9^7 copies of `a`, which would not finish).
  EXPECT_TRUE(ErrorAt(r.diags, "more than 200000 nodes once aliases are expanded", 7, 12));
  EXPECT_THAT(hint_of(r.diags, "aliases are expanded"), HasSubstr("alias"));
  EXPECT_FALSE(r.graph.has_value());
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
}

TEST(YamlDiagnostics, EmptyFile) {
  for (const char* text : {"", "\n\n", "# only a comment\n"}) {
    const auto r = load_and_compile(text);
    EXPECT_TRUE(ErrorAt(r.diags, "the file is empty", 1, 1)) << "text: \"" << text << "\"";
    EXPECT_THAT(hint_of(r.diags, "empty"), HasSubstr("framegraph: 1"));
    EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
    EXPECT_FALSE(r.graph.has_value());
  }
}

TEST(YamlDiagnostics, MissingFileIsNamed) {
  const std::string path = ::testing::TempDir() + "fg_no_such_dir/no_such_graph.yaml";
  Diagnostics diags;
  GraphDesc partial;
  auto g = yaml::load_graph_file(path, registry(), diags, {}, &partial);
  EXPECT_FALSE(g.has_value());
  // The line is unknown (0), so it renders as `path: error: ...`.
  EXPECT_TRUE(ErrorAt(diags, "cannot read: file not found", 0, 0, path));
  EXPECT_EQ(diags.error_count(), 1) << diags.format();
  EXPECT_THAT(diags.format(), HasSubstr(path + ": error: cannot read: file not found"));
  EXPECT_TRUE(partial.passes.empty());
}

TEST(YamlDiagnostics, DirectoryIsNotReadAsAFile) {
  std::string dir = ::testing::TempDir() + "fg_yaml_dir_XXXXXX";
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  Diagnostics diags;
  auto g = yaml::load_graph_file(dir, registry(), diags);
  rmdir(dir.c_str());
  EXPECT_FALSE(g.has_value());
  ASSERT_EQ(diags.error_count(), 1) << diags.format();
  const Diagnostic& d = diags.items().front();
  EXPECT_EQ(d.loc.file, dir);
  EXPECT_EQ(d.loc.line, 0);
  // A directory has no size to complain about; say what it is.
  EXPECT_THAT(d.message, ::testing::Not(HasSubstr("bytes"))) << format_diagnostic(d);
  EXPECT_THAT(d.message + " " + d.hint, HasSubstr("directory")) << format_diagnostic(d);
}

// ---------------------------------------------------------------------------------------------
// Everything in one run.

TEST(YamlDiagnostics, SeveralErrorsAreAllReportedInOneRun) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  a: { format: rgba16f }
  b: { format: rgba16f }
  hdr: { format: rgba16f, imported: true }
passes:
  - name: first
    reads: { b: sampled }
    writes: { a: storage }
  - name: second
    reads: { a: sampled }
    writes: { b: storage }
  - name: blur
    type: blurr
    inputs: { color: hdr }
    outputs: { color: blurred }
  - name: tonemap
    type: tonemap
    params: { exposur: 1.0 }
    inputs: { color: missing }
    outputs: { color: ldr }
outputs: [ ldr, b, blurred ]
)");
  EXPECT_TRUE(r.compiled);
  EXPECT_TRUE(ErrorAt(r.diags, "unknown type 'blurr'", 14, 11));
  EXPECT_TRUE(ErrorAt(r.diags, "has no param 'exposur'", 19, 15));
  EXPECT_TRUE(ErrorAt(r.diags, "reads undefined resource 'missing'", 20, 22));
  EXPECT_TRUE(ErrorAt(r.diags, "dependency cycle: 'first' -> 'second' -> 'first'", 7, 5));
  EXPECT_EQ(r.diags.error_count(), 4) << r.diags.format();
}

}  // namespace yaml_diagnostics_test
}  // namespace
}  // namespace fg

// ---------------------------------------------------------------------------------------------
// Text that no writer could print is stopped at the loader.

namespace fg {
namespace {
namespace yaml_diagnostics_test {

TEST(YamlDiagnostics, InvalidUtf8InAValueIsAnErrorAtIt) {
  const auto r = load_and_compile(
      "framegraph: 1\nresources:\n  hdr: { format: rgba16f, imported: true }\n"
      "passes:\n  - name: tone\xFFmap\n    type: tonemap\n"
      "    inputs: { color: hdr }\n    outputs: { color: ldr }\noutputs: [ ldr ]\n");
  EXPECT_TRUE(ErrorAt(r.diags, "not valid UTF-8 (byte 0xFF at offset 4", 5, 11));
  EXPECT_THAT(hint_of(r.diags, "not valid UTF-8"), HasSubstr("UTF-8"));
}

TEST(YamlDiagnostics, NamesOutsideTheDocumentedCharactersAreErrors) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  "my hdr": { format: rgba16f, imported: true }
  "r\u00e9sum\u00e9": { format: rgba16f }
passes:
  - name: "tone<map>"
    type: tonemap
    inputs: { color: "my hdr" }
    outputs: { color: ldr }
outputs: [ ldr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "resource name 'my hdr' contains ' '", 3, 3));
  EXPECT_TRUE(ErrorAt(r.diags, "resource name 'r\xC3\xA9sum\xC3\xA9' contains", 4, 3));
  EXPECT_TRUE(ErrorAt(r.diags, "pass name 'tone<map>' contains '<'", 6, 5));
  EXPECT_THAT(hint_of(r.diags, "contains ' '"), HasSubstr("ASCII letters, digits and _ - . : /"));
}

TEST(YamlDiagnostics, ANameLongerThanTheLimitIsAnError) {
  const std::string name(200, 'n');
  const auto r =
      load_and_compile("framegraph: 1\nresources:\n  " + name + ": { format: rgba16f }\npasses: []\noutputs: []\n");
  EXPECT_TRUE(ErrorAt(r.diags, "is longer than 128 bytes", 3, 3));
}

TEST(YamlDiagnostics, AHugeUnknownValueIsQuotedShort) {
  // A megabyte-long value: the error quotes a prefix and its length, and no suggestion is searched.
  const std::string value(1 << 20, 'k');
  const auto r =
      load_and_compile("framegraph: 1\nresources:\n  hdr: { format: " + value + " }\npasses: []\noutputs: []\n");
  const Diagnostic* e = find_error(r.diags, "unknown format");
  ASSERT_NE(e, nullptr) << r.diags.format().substr(0, 400);
  EXPECT_THAT(e->message, HasSubstr("(1048576 bytes)"));
  EXPECT_LT(e->message.size() + e->hint.size(), 1000u);
}

}  // namespace yaml_diagnostics_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace yaml_diagnostics_test {

TEST(YamlDiagnostics, ABufferSizeBeyondTheLimitIsAnErrorAtItsValue) {
  const auto r = load_and_compile(R"(framegraph: 1
resources:
  counts: { kind: buffer, size: 9223372036854775807 }
passes:
  - name: fill
    writes: { counts: storage }
outputs: [ counts ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "buffer size 9223372036854775807 is beyond the limit of 1099511627776 bytes", 3, 33));
}

// ---------------------------------------------------------------------------------------------
// Line endings, NUL bytes, numbers beyond an int64, and files that are not regular files.

std::string with_line_ends(std::string text, const std::string& end) {
  std::string out;
  for (char c : text) out += c == '\n' ? end : std::string(1, c);
  return out;
}

// The fg before this fix read a graph with CR-only line endings (old Mac files) as one line and
// said "the file is empty". A lone CR ends a line, as YAML says, and positions stay right.
TEST(YamlDiagnostics, CrOnlyAndCrLfLineEndingsAreLineBreaks) {
  for (const std::string end : {"\r", "\r\n"}) {
    const auto ok = load_and_compile(with_line_ends(std::string("framegraph: 1\n") + kValidBody, end));
    EXPECT_TRUE(ok.graph.has_value()) << ok.diags.format();
    EXPECT_EQ(ok.diags.error_count(), 0) << ok.diags.format();
    EXPECT_EQ(ok.graph ? ok.graph->passes.size() : 0u, 1u);
    // An error keeps its line and column.
    const auto bad = load_and_compile(with_line_ends(std::string("framegraph: 2\n") + kValidBody, end));
    EXPECT_TRUE(ErrorAt(bad.diags, "schema version 2 is not supported", 1, 13));
    const auto late = load_and_compile(with_line_ends("framegraph: 1\nresources:\n  hdr: { format: rgba16g }\n", end));
    EXPECT_TRUE(ErrorAt(late.diags, "unknown format 'rgba16g'", 3, 18));
  }
}

// yaml-cpp reads a NUL as the start of an escape: the fg before this fix turned `gbu<NUL>ffer`
// into the name 'gbu\x0Cfer', and said "unknown escape character" for one at a line's start.
TEST(YamlDiagnostics, ANulByteIsNamedWithItsLineAndColumn) {
  std::string text = std::string("framegraph: 1\n") + kValidBody;
  text.insert(text.find("tonemap") + 3, 1, '\0');
  const auto r = load_and_compile(text);
  const int line = 5;  // `  - name: ton<NUL>emap`
  EXPECT_TRUE(ErrorAt(r.diags, "the file contains a NUL byte at line 5, column 14", line, 14));
  EXPECT_EQ(r.diags.error_count(), 1) << r.diags.format();
  EXPECT_FALSE(r.graph.has_value());
}

// A number with more digits than an int64 holds was "must be an integer, got '...'", which it
// is: it is out of range, and the message says the largest value the key takes.
TEST(YamlDiagnostics, ANumberBeyondAnInt64IsOutOfRangeNamingTheLimit) {
  const auto r = load_and_compile(R"(framegraph: 1
size: [1280, 123456789012345678901]
resources:
  counts: { kind: buffer, size: 12345678901234567890 }
  hdr: { format: rgba16f, layers: 99999999999999999999, mips: -99999999999999999999 }
passes:
  - name: fill
    writes: { counts: storage, hdr: storage }
outputs: [ counts, hdr ]
)");
  EXPECT_TRUE(ErrorAt(r.diags, "size height '123456789012345678901' is out of range: the limit is 65535", 2, 14));
  EXPECT_TRUE(
      ErrorAt(r.diags, "buffer size '12345678901234567890' is out of range: the limit is 1099511627776", 4, 33));
  EXPECT_TRUE(ErrorAt(r.diags, "layers '99999999999999999999' is out of range: the limit is 2048", 5, 35));
  EXPECT_TRUE(ErrorAt(r.diags, "mips '-99999999999999999999' is out of range: it is far below zero", 5, 63));
  EXPECT_EQ(find_error(r.diags, "must be an integer"), nullptr) << r.diags.format();
}

struct TempFolder {
  std::string dir = ::testing::TempDir() + "fg_yaml_files_XXXXXX";
  TempFolder() { EXPECT_NE(mkdtemp(dir.data()), nullptr); }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

// A graph is read as a regular file with its limit. The fg before this fix blocked forever on a
// FIFO (plugin_requests_file read it first, then load_graph_file waited for a second writer)
// and read a link to /dev/zero until std::bad_alloc aborted it.
TEST(YamlDiagnostics, AGraphThatIsNotARegularFileIsRefusedNamingWhatItIs) {
  TempFolder t;
  const std::string fifo = t.dir + "/pipe.yaml", zero = t.dir + "/zero.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", zero);
  for (const auto& [path, kind] : {std::pair{fifo, "a FIFO (named pipe)"}, std::pair{zero, "a character device"}}) {
    Diagnostics d;
    EXPECT_TRUE(yaml::plugin_requests_file(path, d).empty());
    EXPECT_TRUE(d.empty()) << "load_graph_file reports it: " << d.format();
    EXPECT_FALSE(yaml::load_graph_file(path, registry(), d));
    ASSERT_EQ(d.error_count(), 1) << d.format();
    EXPECT_TRUE(ErrorAt(d, std::string("cannot read: it is ") + kind + ", not a regular file", 0, 0, path));
    EXPECT_THAT(hint_of(d, "cannot read"), HasSubstr("pipeline file"));
  }
  // Over the limit: refused before it is read, naming the limit.
  const std::string big = t.dir + "/big.yaml";
  std::ofstream(big, std::ios::binary) << "framegraph: 1\n" << std::string(100, '#');
  Diagnostics d;
  yaml::LoadLimits limits;
  limits.max_file_bytes = 64;
  EXPECT_FALSE(yaml::load_graph_file(big, registry(), d, limits));
  EXPECT_TRUE(ErrorAt(d, "the pipeline file is larger than the limit of 64 bytes", 0, 0, big));
}

}  // namespace yaml_diagnostics_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace yaml_diagnostics_test {

// A cube map is six square layers: `cube: true` gives them, a contrary layer count or a
// non-square extent is refused at the resource's line, and a good one compiles with six layers.
TEST(YamlDiagnostics, ACubeMapHasSixSquareLayers) {
  const auto bad = load_and_compile(R"(framegraph: 1
size: [64, 64]
resources:
  a: { format: rgba16f, extent: [32, 16], cube: true }
  b: { format: rgba16f, extent: [32, 32], cube: true, layers: 4 }
passes:
  - name: fill
    writes: { a: storage, b: storage }
outputs: [ a, b ]
)");
  EXPECT_TRUE(ErrorAt(bad.diags, "cube map 'a' has faces of 32x16 texels", 4, 3));
  EXPECT_THAT(hint_of(bad.diags, "cube map 'a'"), HasSubstr("square"));
  EXPECT_TRUE(ErrorAt(bad.diags, "cube map 'b' has 4 layers", 5, 3));
  const auto good = load_and_compile(R"(framegraph: 1
size: [64, 64]
resources:
  c: { format: rgba16f, extent: [32, 32], cube: true, mips: full }
passes:
  - name: fill
    writes: { c: storage }
outputs: [ c ]
)");
  EXPECT_FALSE(good.diags.has_errors()) << good.diags.format();
  ASSERT_TRUE(good.graph.has_value());
  EXPECT_TRUE(good.graph->resources.at(0).cube);
  EXPECT_EQ(good.graph->resources.at(0).layers, 6u);
}

}  // namespace yaml_diagnostics_test
}  // namespace
}  // namespace fg
