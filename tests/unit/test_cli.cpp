// The `fg` command line, run as a process: exit codes (0 ok, 1 invalid input, 2 usage error),
// what goes to stdout and stderr, the stable fields of `fg plan --json`, and which FLIP
// `fg compare` reports.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"

namespace fg {
namespace {
namespace cli_test {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using json = nlohmann::json;

const std::string kFg = std::string(FG_BINARY_DIR) + "/fg";
const std::string kDefaultGraph = std::string(FG_SOURCE_DIR) + "/graphs/default.yaml";

struct Output {
  int code = -1;  ///< exit status; -1 when the process did not exit normally
  std::string out;
  std::string err;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Each test gets a fresh directory for its YAML files and the captured streams.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "fg_cli_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr) << "mkdtemp " << tmpl;
    dir_ = tmpl;
    ASSERT_TRUE(std::filesystem::exists(kFg)) << kFg << " is not built";
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Runs `fg ARGS` (ARGS is shell text) and captures its exit code, stdout and stderr.
  Output fg(const std::string& args) {
    const std::string out = dir_ + "/stdout.txt", err = dir_ + "/stderr.txt";
    const std::string cmd = quoted(kFg) + " " + args + " >" + quoted(out) + " 2>" + quoted(err) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Output o;
    o.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read_file(out);
    o.err = read_file(err);
    return o;
  }

  std::string dir_;
};

// A graph with a pass nothing needs (`unused`) next to a live one.
constexpr const char* kCulledGraph = R"(framegraph: 1
size: [320, 180]
resources:
  hdr: { format: rgba16f, imported: true }
  scratch: { format: rgba16f }
passes:
  - name: unused
    reads: { hdr: sampled }
    writes: { scratch: storage }
  - name: tonemap
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

// The undefined resource `hrd` is at line 7, column 22.
constexpr const char* kInvalidGraph = R"(framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tonemap
    type: tonemap
    inputs: { color: hrd }
    outputs: { color: ldr }
outputs: [ ldr ]
)";

TEST_F(Cli, PlanOfTheDefaultGraphPrintsText) {
  const auto r = fg("plan " + quoted(kDefaultGraph));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("output 1920x1080"));
  EXPECT_THAT(r.out, HasSubstr("passes (execution order):"));
  EXPECT_THAT(r.out, HasSubstr("tonemap [tonemap]"));
  EXPECT_THAT(r.out, HasSubstr("memory: unaliased"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("error")));
}

TEST_F(Cli, PlanJsonHasTheStableFields) {
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out;
  ASSERT_TRUE(j.contains("passes") && j["passes"].is_array());
  ASSERT_TRUE(j.contains("resources") && j["resources"].is_array());
  ASSERT_TRUE(j.contains("memory") && j["memory"].is_object());
  EXPECT_EQ(j["output_size"], json::array({1920, 1080}));

  // Every pass of the default graph is live.
  const std::size_t n = j["passes"].size();
  ASSERT_GE(n, 9u);
  std::set<int> orders;
  for (const auto& p : j["passes"]) {
    SCOPED_TRACE(p.dump());
    for (const char* k : {"name", "type", "order", "culled", "reads", "writes", "barriers"})
      EXPECT_TRUE(p.contains(k)) << k;
    EXPECT_TRUE(p["name"].is_string());
    EXPECT_TRUE(p["type"].is_string());
    EXPECT_TRUE(p["culled"].is_boolean());
    EXPECT_FALSE(p["culled"].get<bool>());
    ASSERT_TRUE(p["order"].is_number_integer());
    orders.insert(p["order"].get<int>());
    EXPECT_TRUE(p["reads"].is_array());
    EXPECT_TRUE(p["writes"].is_array());
    EXPECT_TRUE(p["barriers"].is_array());
    for (const auto& a : p["reads"]) EXPECT_TRUE(a.contains("resource") && a.contains("access"));
    for (const auto& a : p["writes"]) EXPECT_TRUE(a.contains("resource") && a.contains("access"));
  }
  EXPECT_EQ(orders.size(), n);  // each position once
  EXPECT_EQ(*orders.begin(), 0);
  EXPECT_EQ(*orders.rbegin(), static_cast<int>(n) - 1);

  for (const auto& res : j["resources"]) {
    SCOPED_TRACE(res.dump());
    for (const char* k : {"name", "kind", "format", "extent", "bytes", "history", "imported", "first_use", "last_use",
                          "heap", "offset"})
      EXPECT_TRUE(res.contains(k)) << k;
    EXPECT_TRUE(res["name"].is_string());
    EXPECT_EQ(res["kind"], "texture");
    EXPECT_TRUE(res["format"].is_string());
    ASSERT_TRUE(res["extent"].is_array());
    EXPECT_EQ(res["extent"].size(), 2u);
    EXPECT_TRUE(res["bytes"].is_number_unsigned());
    EXPECT_GT(res["bytes"].get<std::uint64_t>(), 0u);
    EXPECT_TRUE(res["history"].is_boolean());
    EXPECT_TRUE(res["imported"].is_boolean());
    EXPECT_TRUE(res["first_use"].is_number_integer());
    EXPECT_TRUE(res["last_use"].is_number_integer());
    EXPECT_LE(res["first_use"].get<int>(), res["last_use"].get<int>());
    EXPECT_TRUE(res["heap"].is_number_integer());
    EXPECT_TRUE(res["offset"].is_number_unsigned());
  }

  const auto& m = j["memory"];
  for (const char* k : {"unaliased_bytes", "aliased_bytes", "peak_live_bytes", "heaps"})
    EXPECT_TRUE(m.contains(k)) << k;
  ASSERT_TRUE(m["heaps"].is_array());
  EXPECT_FALSE(m["heaps"].empty());
  const auto unaliased = m["unaliased_bytes"].get<std::uint64_t>();
  const auto aliased = m["aliased_bytes"].get<std::uint64_t>();
  const auto peak = m["peak_live_bytes"].get<std::uint64_t>();
  EXPECT_GT(peak, 0u);
  EXPECT_LE(peak, aliased);
  EXPECT_LE(aliased, unaliased);
}

TEST_F(Cli, SizeOverridesTheFilesSize) {
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --json --size 320x180");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j["output_size"], json::array({320, 180}));
  for (const auto& res : j["resources"])
    if (res["name"] == "ldr") {
      EXPECT_EQ(res["extent"], json::array({320, 180}));
    }
}

TEST_F(Cli, PlanDotIsADigraph) {
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --dot");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("digraph"));
  EXPECT_THAT(r.out, HasSubstr("\"pass:taa\""));
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_THAT(r.out, HasSubstr("}\n"));
}

TEST_F(Cli, JsonAndDotTogetherIsAUsageError) {
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --json --dot");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(Cli, HistoryResourceAppearsAsNameAndPrev) {
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  std::set<std::string> names;
  for (const auto& res : j["resources"]) names.insert(res["name"].get<std::string>());
  for (const char* h : {"taa_out", "reflection"}) {
    EXPECT_TRUE(names.count(h)) << h;
    EXPECT_TRUE(names.count(std::string(h) + "@prev")) << h << "@prev";
  }
  EXPECT_FALSE(names.count("ldr@prev"));  // not history
  for (const auto& res : j["resources"])
    if (res["name"] == "taa_out" || res["name"] == "taa_out@prev") {
      EXPECT_TRUE(res["history"].get<bool>());
    }

  // The TAA pass reads the previous copy by that name.
  bool taa_reads_prev = false;
  for (const auto& p : j["passes"])
    if (p["name"] == "taa")
      for (const auto& a : p["reads"]) taa_reads_prev = taa_reads_prev || a["resource"] == "taa_out@prev";
  EXPECT_TRUE(taa_reads_prev);

  const auto dot = fg("plan " + quoted(kDefaultGraph) + " --dot");
  EXPECT_THAT(dot.out, HasSubstr("\"res:taa_out\""));
  EXPECT_THAT(dot.out, HasSubstr("\"res:taa_out@prev\""));
}

TEST_F(Cli, CulledPassesHaveCulledTrueAndNullOrder) {
  const auto path = write("culled.yaml", kCulledGraph);
  const auto r = fg("plan " + quoted(path) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  ASSERT_EQ(j["passes"].size(), 2u);
  const auto& unused = j["passes"][0];
  const auto& tonemap = j["passes"][1];
  EXPECT_EQ(unused["name"], "unused");
  EXPECT_TRUE(unused["culled"].get<bool>());
  EXPECT_TRUE(unused["order"].is_null());
  EXPECT_TRUE(unused["type"].is_null());  // abstract
  EXPECT_TRUE(unused["barriers"].empty());
  EXPECT_EQ(tonemap["name"], "tonemap");
  EXPECT_FALSE(tonemap["culled"].get<bool>());
  EXPECT_EQ(tonemap["order"], 0);

  const auto text = fg("plan " + quoted(path));
  EXPECT_THAT(text.out, HasSubstr("culled (nothing live reads their outputs):\n  unused\n"));
}

// `x@prev2`: fg plan lists the three copies, text and JSON, with the rotation of their slot heaps.
TEST_F(Cli, PlanShowsTheCopiesOfHistoryDeeperThanOneFrame) {
  const auto path = write("prev2.yaml", R"(framegraph: 1
resources:
  x: { format: rgba16f, history: true, first_frame: clear }
  a: { format: rgba16f }
passes:
  - name: make
    writes: { x: storage }
  - name: look_back
    reads: { x: sampled, x@prev2: sampled }
    writes: { a: storage }
outputs: [ a ]
)");
  const auto text = fg("plan " + quoted(path));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("copy 1 of 3 (1 frame old)"));
  EXPECT_THAT(text.out, HasSubstr("x@prev2"));
  const auto r = fg("plan " + quoted(path) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  std::vector<std::string> copies;
  for (const auto& res : j["resources"])
    if (res.contains("copies")) {
      EXPECT_EQ(res["copies"], 3);
      copies.push_back(res["name"].get<std::string>() + "/" + std::to_string(res["age"].get<int>()));
    }
  EXPECT_EQ(copies, (std::vector<std::string>{"x/0", "x@prev/1", "x@prev2/2"}));
  int slots = 0;
  for (const auto& h : j["memory"]["heaps"]) slots += h.contains("copies") ? 1 : 0;
  EXPECT_EQ(slots, 3);
}

TEST_F(Cli, InvalidGraphExits1WithLocatedErrorsOnStderrOnly) {
  const auto path = write("bad.yaml", kInvalidGraph);
  for (const char* cmd : {"plan", "plan --json", "plan --dot", "validate"}) {
    SCOPED_TRACE(cmd);
    std::string c = cmd;
    const auto sp = c.find(' ');
    const std::string args =
        sp == std::string::npos ? c + " " + quoted(path) : c.substr(0, sp) + " " + quoted(path) + c.substr(sp);
    const auto r = fg(args);
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
    EXPECT_THAT(r.err, StartsWith(path + ":7:22: error: pass 'tonemap' reads undefined resource 'hrd'\n"));
    EXPECT_THAT(r.err, HasSubstr("  hint: did you mean 'hdr'?"));
    EXPECT_THAT(r.err, HasSubstr(path + ": 1 error(s)"));
  }
}

TEST_F(Cli, InvalidUtf8InANameIsALocatedErrorForEveryWriter) {
  // Before, `fg validate` accepted the name and `fg plan --json` aborted in the JSON writer.
  const auto path =
      write("utf8.yaml", std::string("framegraph: 1\nresources:\n  hdr: { format: rgba16f, imported: true }\n"
                                     "passes:\n  - name: tone\xC3\x28map\n    type: tonemap\n"
                                     "    inputs: { color: hdr }\n    outputs: { color: ldr }\n"
                                     "outputs: [ ldr ]\n"));
  for (const char* cmd : {"validate", "plan", "plan --json", "plan --dot"}) {
    SCOPED_TRACE(cmd);
    std::string c = cmd;
    const auto sp = c.find(' ');
    const auto r =
        fg(sp == std::string::npos ? c + " " + quoted(path) : c.substr(0, sp) + " " + quoted(path) + c.substr(sp));
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_THAT(r.err, StartsWith(path + ":5:11: error: this value is not valid UTF-8"));
  }
}

TEST_F(Cli, SyntaxErrorExits1) {
  const auto path = write("syntax.yaml", "framegraph: 1\nresources:\n  hdr: format: rgba16f\n");
  const auto r = fg("validate " + quoted(path));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, StartsWith(path + ":3:14: error: YAML syntax error"));
}

TEST_F(Cli, MissingGraphFileExits1) {
  const std::string path = dir_ + "/does_not_exist.yaml";
  const auto r = fg("plan " + quoted(path));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, StartsWith(path + ": error: cannot read: file not found"));
}

TEST_F(Cli, ValidatePrintsOkForAValidGraph) {
  const auto r = fg("validate " + quoted(kDefaultGraph));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith(kDefaultGraph + ": ok ("));
  EXPECT_THAT(r.out, HasSubstr(" passes live, "));
}

TEST_F(Cli, UsageErrorsExit2) {
  const std::string g = quoted(kDefaultGraph);
  const std::vector<std::string> cases = {
      "",                        // no subcommand
      "frobnicate",              // unknown subcommand
      "plan",                    // missing GRAPH
      "plan " + g + " --bogus",  // unknown flag
      "--bogus plan " + g,       // unknown global flag
      "plan " + g + " --size",   // missing value
      "plan " + g + " --size 0x5",
      "plan " + g + " --size 1280",
      "plan " + g + " --size 1280x",
      "plan " + g + " --size x720",
      "plan " + g + " --size 12a0x720",
      "plan " + g + " --size -5x5",
      "validate " + g + " --size big",
      "plan " + g + " --max-heap-bytes lots",
      "plan " + g + " --max-heap-bytes -1",  // was accepted (wrapped to 2^64 - 1)
      "plan " + g + " --max-heap-bytes 100",
      "plan " + g + " --max-heap-bytes 2199023255552",
      "run " + g + " --frames 0",
      "run " + g + " --frames 100001",
      "compare a.png b.png --ppd 1e6",  // ran for minutes or aborted with std::length_error
      "compare a.png b.png --ppd 0",
      "compare a.png b.png --ppd nan",
      "passes taa --bogus",
  };
  for (const auto& args : cases) {
    SCOPED_TRACE("fg " + args);
    const auto r = fg(args);
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  }
}

TEST_F(Cli, SizeBeyondTheExtentLimitIsOneUsageError) {
  // A WxH that parses but exceeds the largest texture (16384) is as bad a --size as "0x5": one
  // message and exit 2, not one error per resource of the graph.
  const auto r = fg("plan " + quoted(kDefaultGraph) + " --size 20000x20000");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, HasSubstr("16384"));
  EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;  // a message and perhaps a hint
}

TEST_F(Cli, RunRefusesAnOutputTooLargeForPngBeforeRendering) {
  // Before, 16384x16384 rendered for minutes and then failed to write the PNG.
  const std::string out = dir_ + "/big";
  const auto r = fg("run " + quoted(kDefaultGraph) + " --size 16384x16384 --out " + quoted(out));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("output 'ldr': image 16384x16384 is too large for PNG output"));
  EXPECT_THAT(r.err, HasSubstr("hint: render it smaller with --size"));
  const bool empty = !std::filesystem::exists(out) || std::filesystem::is_empty(out);
  EXPECT_TRUE(empty) << "the run wrote files";
}

TEST_F(Cli, HelpExits0) {
  for (const char* args : {"--help", "-h", "plan --help", "passes --help"}) {
    SCOPED_TRACE(args);
    const auto r = fg(args);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("Usage"));
  }
  const auto top = fg("--help");
  for (const char* sub : {"plan", "validate", "passes"}) EXPECT_THAT(top.out, HasSubstr(sub));
  EXPECT_THAT(fg("plan --help").out, HasSubstr("--json"));
}

TEST_F(Cli, PassesTaaListsItsSlotsAndParams) {
  const auto r = fg("passes taa");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("taa  (taa, compute)"));
  for (const char* p :
       {"history_filter", "rectification", "variance_gamma", "blend", "luma_weighting", "dilate_motion"})
    EXPECT_THAT(r.out, HasSubstr("    " + std::string(p) + "  ")) << p;
  EXPECT_THAT(r.out, HasSubstr("{none, aabb_clamp, aabb_clip, variance_clip}"));
  EXPECT_THAT(r.out, HasSubstr("[0.25, 4]"));
  EXPECT_THAT(r.out, HasSubstr("history (@prev)"));
  EXPECT_EQ(r.out.find("tonemap"), std::string::npos) << "only the named type is listed";

  const auto j = fg("passes taa --json");
  ASSERT_EQ(j.code, 0) << j.err;
  const auto parsed = json::parse(j.out);
  ASSERT_EQ(parsed.size(), 1u);
  EXPECT_EQ(parsed[0]["name"], "taa");
  std::set<std::string> params;
  for (const auto& p : parsed[0]["params"]) params.insert(p["name"].get<std::string>());
  EXPECT_TRUE(params.count("rectification") && params.count("history_filter") && params.count("blend"));
  // Quality knobs say so, with the values a sweep tries.
  EXPECT_THAT(r.out, HasSubstr("quality knob, swept over: 0, 0.3, 0.5, 0.7"));
  for (const auto& p : parsed[0]["params"]) {
    if (p["name"] == "motion_blend") {
      EXPECT_EQ(p["quality_knob"], true);
      EXPECT_EQ(p["sweep"], json::array({"0", "0.3", "0.5", "0.7"}));
    }
    if (p["name"] == "luma_weighting") {
      EXPECT_FALSE(p.contains("sweep"));
    }
  }
}

TEST_F(Cli, PassesWithoutATypeListsEveryType) {
  const auto r = fg("passes --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  std::set<std::string> names;
  for (const auto& t : j) names.insert(t["name"].get<std::string>());
  EXPECT_EQ(names.size(), j.size());
  for (const char* t : {"scene.gbuffer", "scene.lighting", "hiz.build", "ssr.linear", "ssr.hiz", "reflect.reproject",
                        "composite", "taa", "dof.gather", "dof.naive", "tonemap"})
    EXPECT_TRUE(names.count(t)) << t;
}

TEST_F(Cli, PassesOfAnUnknownTypeExits1) {
  const auto r = fg("passes nope");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, HasSubstr("unknown pass type 'nope'"));
  EXPECT_THAT(r.err, HasSubstr("hint:"));

  const auto near = fg("passes ssr.hix");
  EXPECT_EQ(near.code, 1);
  EXPECT_THAT(near.err, HasSubstr("did you mean 'ssr.hiz'"));
}

// --- fg compare: HDR-FLIP for EXR input, LDR-FLIP for PNGs ---------------------------------------

// A 12x10 linear image: a dim gradient, with a bright block whose level is `bright`.
io::Image hdr_scene(float bright) {
  io::Image img{12, 10, 3, {}};
  for (std::uint32_t y = 0; y < img.height; ++y)
    for (std::uint32_t x = 0; x < img.width; ++x) {
      const float v = x >= 4 && x < 8 && y >= 3 && y < 7 ? bright : 0.05f + 0.1f * static_cast<float>(x + y);
      img.pixels.insert(img.pixels.end(), {v, 0.9f * v, 0.8f * v});
    }
  return img;
}

class CliCompare : public Cli {
 protected:
  std::string exr(const std::string& name, const io::Image& image) {
    const std::string path = dir_ + "/" + name;
    Diagnostics diags;
    EXPECT_TRUE(io::write_exr(path, image, diags, {io::ExrPixelType::float32, io::ExrCompression::zip}))
        << diags.format();
    return path;
  }
  std::string png(const std::string& name, const io::Image& image) {
    const std::string path = dir_ + "/" + name;
    Diagnostics diags;
    EXPECT_TRUE(io::write_png(path, io::to_srgb8(image), diags)) << diags.format();
    return path;
  }
};

TEST_F(CliCompare, TwoExrFilesGetHdrFlipAndItsExposures) {
  const io::Image ref = hdr_scene(40.0f), test = hdr_scene(55.0f);
  const std::string a = exr("ref.exr", ref), b = exr("test.exr", test);
  const std::string heat = dir_ + "/heat.png";

  const auto r = fg("compare --json --heatmap " + quoted(heat) + " " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(r.code, 0) << r.err;
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out;
  EXPECT_EQ(j["flip_kind"], "hdr");
  ASSERT_TRUE(j["flip_exposures"].is_object()) << r.out;
  metrics::HdrFlipExposures expected;
  const double flip = metrics::hdr_flip(ref, test, 67.0, nullptr, &expected);
  EXPECT_NEAR(j["flip_exposures"]["start"].get<double>(), expected.start, 1e-9);
  EXPECT_NEAR(j["flip_exposures"]["stop"].get<double>(), expected.stop, 1e-9);
  EXPECT_EQ(j["flip_exposures"]["count"].get<int>(), expected.count);
  EXPECT_GE(expected.count, 2);
  EXPECT_LT(expected.start, expected.stop);
  EXPECT_NEAR(j["flip"].get<double>(), flip, 1e-9);
  EXPECT_GT(flip, 0.0);
  EXPECT_TRUE(std::filesystem::exists(heat));

  const auto text = fg("compare " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("flip_kind: hdr\n"));
  EXPECT_THAT(text.out, HasSubstr("flip_exposures: start "));
  EXPECT_THAT(text.out, HasSubstr(" count " + std::to_string(expected.count) + "\n"));

  // One EXR is enough for hdr; the PNG is sRGB-decoded to linear first.
  const auto mixed = fg("compare --json " + quoted(a) + " " + quoted(png("test.png", test)));
  ASSERT_EQ(mixed.code, 0) << mixed.err;
  EXPECT_EQ(json::parse(mixed.out)["flip_kind"], "hdr");
}

TEST_F(CliCompare, TwoPngsGetLdrFlip) {
  const io::Image ref = hdr_scene(0.9f), test = hdr_scene(0.6f);  // within [0, 1]
  const std::string a = png("ref.png", ref), b = png("test.png", test);
  const auto r = fg("compare --json " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["flip_kind"], "ldr");
  EXPECT_TRUE(j["flip_exposures"].is_null()) << r.out;
  Diagnostics diags;
  const auto ra = io::read_image(a, diags), rb = io::read_image(b, diags);
  ASSERT_TRUE(ra && rb) << diags.format();
  EXPECT_NEAR(j["flip"].get<double>(), metrics::flip(*ra, *rb), 1e-9);

  const auto text = fg("compare " + quoted(a) + " " + quoted(b));
  EXPECT_THAT(text.out, HasSubstr("flip_kind: ldr\n"));
  EXPECT_THAT(text.out, ::testing::Not(HasSubstr("flip_exposures")));
}

// With `alpha` set, the same colours with an alpha channel of that value.
io::Image with_alpha(const io::Image& rgb, float alpha) {
  io::Image out{rgb.width, rgb.height, 4, {}};
  for (std::size_t i = 0; i < std::size_t{rgb.width} * rgb.height; ++i)
    out.pixels.insert(out.pixels.end(), {rgb.pixels[i * 3], rgb.pixels[i * 3 + 1], rgb.pixels[i * 3 + 2], alpha});
  return out;
}

TEST_F(CliCompare, AnRgbReferenceAgainstAnRgbaCaptureComparesTheColourChannels) {
  const io::Image scene = hdr_scene(0.9f);
  const std::string rgb = png("ref.png", scene), rgba = png("capture.png", with_alpha(scene, 0.5f));
  const auto r = fg("compare --json " + quoted(rgb) + " " + quoted(rgba));
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["psnr"].is_null()) << "the same colours: infinite PSNR\n" << r.out;
  EXPECT_EQ(j["flip"].get<double>(), 0.0);
  EXPECT_EQ(j["channels"], "rgb");
  ASSERT_EQ(j["channel_notes"].size(), 1u) << r.out;
  EXPECT_THAT(j["channel_notes"][0].get<std::string>(), HasSubstr("alpha of " + rgba));
  EXPECT_FALSE(j.contains("alpha_psnr"));
  const auto text = fg("compare " + quoted(rgba) + " " + quoted(rgb));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("channels: rgb (alpha of " + rgba + ")\n"));

  // A different colour is still seen through the alpha channel's presence.
  const auto differs = fg("compare --json " + quoted(rgb) + " " + quoted(png("dim.png", with_alpha(hdr_scene(0.6f), 1.0f))));
  ASSERT_EQ(differs.code, 0) << differs.err;
  EXPECT_GT(json::parse(differs.out)["flip"].get<double>(), 0.0);

  // --alpha compares alpha too, and needs it on both sides.
  const auto missing = fg("compare --alpha " + quoted(rgb) + " " + quoted(rgba));
  EXPECT_EQ(missing.code, 1);
  EXPECT_THAT(missing.err, HasSubstr(rgb));
  EXPECT_THAT(missing.err, HasSubstr("has none"));
  const std::string opaque = png("opaque.png", with_alpha(scene, 1.0f));
  const auto both = fg("compare --json --alpha " + quoted(opaque) + " " + quoted(rgba));
  ASSERT_EQ(both.code, 0) << both.err;
  const json ja = json::parse(both.out);
  EXPECT_EQ(ja["channels"], "rgb+alpha");
  EXPECT_TRUE(ja["psnr"].is_null());
  ASSERT_TRUE(ja["alpha_psnr"].is_number()) << both.out;
  EXPECT_NEAR(ja["alpha_psnr"].get<double>(), 20.0 * std::log10(1.0 / (1.0 - 128.0 / 255.0)), 0.05);
}

TEST_F(CliCompare, AGreyImageAgainstAColourOneIsRepeatedIntoRgb) {
  io::Image grey{8, 6, 1, {}}, colour{8, 6, 3, {}};
  for (int i = 0; i < 48; ++i) {
    const float v = 0.1f + 0.015f * static_cast<float>(i);
    grey.pixels.push_back(v);
    colour.pixels.insert(colour.pixels.end(), {v, v, v});
  }
  const std::string g = png("grey.png", grey), c = png("colour.png", colour);
  const auto r = fg("compare --json " + quoted(g) + " " + quoted(c));
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["psnr"].is_null()) << r.out;
  EXPECT_EQ(j["channels"], "rgb");
  ASSERT_EQ(j["channel_notes"].size(), 1u) << r.out;
  EXPECT_THAT(j["channel_notes"][0].get<std::string>(), HasSubstr("grey " + g + " repeated into rgb"));
}

TEST_F(CliCompare, FlipOptionForcesTheKind) {
  const io::Image ref = hdr_scene(40.0f), test = hdr_scene(55.0f);
  const std::string a = exr("ref.exr", ref), b = exr("test.exr", test);
  const auto ldr = fg("compare --json --flip ldr " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(ldr.code, 0) << ldr.err;
  const json jl = json::parse(ldr.out);
  EXPECT_EQ(jl["flip_kind"], "ldr");
  EXPECT_NEAR(jl["flip"].get<double>(), metrics::flip(metrics::display_encode(ref), metrics::display_encode(test)),
              1e-9);

  const std::string pa = png("ref.png", hdr_scene(0.9f)), pb = png("test.png", hdr_scene(0.6f));
  const auto hdr = fg("compare --json --flip hdr " + quoted(pa) + " " + quoted(pb));
  ASSERT_EQ(hdr.code, 0) << hdr.err;
  const json jh = json::parse(hdr.out);
  EXPECT_EQ(jh["flip_kind"], "hdr");
  EXPECT_TRUE(jh["flip_exposures"].is_object());

  const auto bad = fg("compare --flip medium " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  const auto help = fg("compare --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out, HasSubstr("--flip"));
}

// --- fg compare, issue 32: limits, bounded reads, non-finite pixels, alpha-only EXRs, heat maps ---

TEST_F(CliCompare, AnImageOverThePixelLimitIsRefusedFromItsHeader) {
  // Before: two 16384^2 grey PNGs took 50 s and 12.6 GB, then an uncaught bad_alloc. The limit
  // (8192 x 8192) is read from the IHDR chunk, before any pixel is decoded; this file has no
  // pixel data worth the name.
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const std::string big = write("big.png", "\x89PNG\r\n\x1a\n" + be32(13) + "IHDR" + be32(16384) + be32(16384) +
                                               std::string{8, 0, 0, 0, 0} + be32(0) + be32(0) + "IEND" + be32(0));
  const std::string small = png("small.png", hdr_scene(0.5f));
  const auto r = fg("compare " + quoted(small) + " " + quoted(big));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(big + ": error: the image is 16384x16384 (268435456 pixels), over the limit of "
                                     "67108864 pixels"));
}

TEST_F(CliCompare, AFifoOrADeviceAsAnInputIsRefusedWithoutBlocking) {
  // Before: a FIFO blocked forever and a link to /dev/zero read until bad_alloc.
  const std::string a = png("a.png", hdr_scene(0.5f));
  const std::string fifo = dir_ + "/fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string zero = dir_ + "/zero.png";
  std::filesystem::create_symlink("/dev/zero", zero);
  const auto f = fg("compare " + quoted(a) + " " + quoted(fifo));
  EXPECT_EQ(f.code, 1);
  EXPECT_THAT(f.err, HasSubstr(fifo + ": error: cannot read: it is a FIFO (named pipe), not a regular file"));
  const auto z = fg("compare " + quoted(zero) + " " + quoted(a));
  EXPECT_EQ(z.code, 1);
  EXPECT_THAT(z.err, HasSubstr(zero + ": error: cannot read: it is a character device, not a regular file"));
}

TEST_F(CliCompare, NonFinitePixelsAreCountedAndNeverAPass) {
  // Before: two all-NaN images gave SSIM 1 and FLIP 0 with exit 0.
  io::Image nan = hdr_scene(1.0f);
  for (float& v : nan.pixels) v = std::nanf("");
  const std::string a = exr("a.exr", nan), b = exr("b.exr", nan);
  const auto r = fg("compare --json " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(r.code, 1) << r.err;
  json j;
  ASSERT_NO_THROW(j = json::parse(r.out)) << r.out;
  EXPECT_EQ(j["non_finite_a"], 120);
  EXPECT_EQ(j["non_finite_b"], 120);
  EXPECT_THAT(r.err, HasSubstr("fg: '" + a + "' has 120 pixel(s) holding NaN or infinity"));
  EXPECT_THAT(r.err, HasSubstr("fg: '" + b + "' has 120 pixel(s) holding NaN or infinity"));
  // One infinite pixel in the test image alone fails too; finite images still pass.
  io::Image one = hdr_scene(1.0f);
  one.pixels[0] = std::numeric_limits<float>::infinity();
  const std::string c = exr("c.exr", hdr_scene(1.0f)), d = exr("d.exr", one);
  const auto inf = fg("compare " + quoted(c) + " " + quoted(d));
  EXPECT_EQ(inf.code, 1);
  EXPECT_THAT(inf.out, HasSubstr("non_finite_b: 1"));
  EXPECT_THAT(inf.err, HasSubstr("'" + d + "' has 1 pixel(s) holding NaN or infinity"));
  EXPECT_EQ(fg("compare " + quoted(c) + " " + quoted(c)).code, 0);
}

TEST_F(CliCompare, AnAlphaOnlyExrIsRefused) {
  // Before: an EXR with only an A channel was read as grey and scored. io::write_exr names one
  // channel R; renaming it in the header (same length) makes the alpha-only file.
  const std::string a = exr("alpha.exr", io::Image{4, 4, 1, std::vector<float>(16, 0.5f)});
  std::string bytes = read_file(a);
  const std::size_t at = bytes.find(std::string("chlist\0", 7));
  ASSERT_NE(at, std::string::npos);
  const std::size_t name = bytes.find(std::string("R\0", 2), at + 7);
  ASSERT_NE(name, std::string::npos);
  bytes[name] = 'A';
  write("alpha.exr", bytes);
  const std::string grey = exr("grey.exr", io::Image{4, 4, 1, std::vector<float>(16, 0.5f)});
  const auto r = fg("compare " + quoted(grey) + " " + quoted(a));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.err, HasSubstr(a + ": error: the EXR holds only an alpha channel (A): there is no colour to compare"));
}

TEST_F(CliCompare, AnExrHeatMapIsAnExrOfTheErrorValues) {
  // Before: --heatmap h.exr wrote PNG bytes under the .exr name.
  const io::Image ref = hdr_scene(40.0f), test = hdr_scene(55.0f);
  const std::string a = exr("ref.exr", ref), b = exr("test.exr", test), heat = dir_ + "/h.exr";
  const auto r = fg("compare --json --heatmap " + quoted(heat) + " " + quoted(a) + " " + quoted(b));
  ASSERT_EQ(r.code, 0) << r.err;
  Diagnostics diags;
  io::FileKind kind = io::FileKind::png;
  const auto map = io::read_image(heat, diags, &kind);
  ASSERT_TRUE(map.has_value()) << diags.format();
  EXPECT_EQ(kind, io::FileKind::exr);
  ASSERT_EQ(map->channels, 1u);
  ASSERT_EQ(map->width, 12u);
  ASSERT_EQ(map->height, 10u);
  io::Image want;
  const double flip = metrics::hdr_flip(ref, test, 67.0, &want);
  for (std::size_t i = 0; i < want.pixels.size(); ++i) EXPECT_EQ(map->pixels[i], want.pixels[i]) << i;
  EXPECT_NEAR(json::parse(r.out)["flip"].get<double>(), flip, 1e-12);
  // An extension neither writer has is a usage error, and nothing is written.
  const auto jpg = fg("compare --heatmap " + quoted(dir_ + "/h.jpg") + " " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(jpg.code, 2);
  EXPECT_THAT(jpg.err, HasSubstr("--heatmap writes a PNG (.png) or an OpenEXR file (.exr)"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/h.jpg"));
}

TEST_F(CliCompare, AHeatMapThatIsAnInputIsRefusedHoweverItIsSpelt) {
  // Before: --heatmap B.png overwrote the test image.
  const std::string a = png("a.png", hdr_scene(0.5f)), b = png("b.png", hdr_scene(0.6f));
  const std::string before = read_file(b);
  std::filesystem::create_directories(dir_ + "/sub");
  std::filesystem::create_symlink(b, dir_ + "/link.png");
  for (const std::string& heat : {b, dir_ + "/sub/../b.png", dir_ + "/link.png"}) {
    SCOPED_TRACE(heat);
    const auto r = fg("compare --heatmap " + quoted(heat) + " " + quoted(a) + " " + quoted(b));
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.err, HasSubstr("--heatmap '" + heat + "' is the input '" + b + "'; refusing to overwrite it"));
    EXPECT_EQ(read_file(b), before);
  }
  const auto ok = fg("compare --heatmap " + quoted(dir_ + "/heat.png") + " " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(ok.code, 0) << ok.err;
}


}  // namespace cli_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace cli_test {

class CliExpect : public Cli {};

TEST_F(CliExpect, TheDefaultGraphsExpectationsHoldAndABrokenOneIsNamedWithItsLine) {
  const std::string graph = quoted(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml");
  const std::string rules = std::string(FG_SOURCE_DIR) + "/tools/examples/plan_expectations/default.expect.yaml";
  const auto ok = fg("plan " + graph + " --size 1280x720 --expect " + quoted(rules));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("14 of 14 expectation(s)"));
  EXPECT_TRUE(ok.err.empty()) << ok.err;

  const std::string bad = write("bad.yaml", "expect:\n  - runs_before: [gbuffer, lighting]\n  - culled: taa\n"
                                            "  - memory_at_most: 1 MiB\n");
  const auto fails = fg("plan " + graph + " --expect " + quoted(bad));
  EXPECT_EQ(fails.code, 1);
  EXPECT_THAT(fails.out, HasSubstr("1 of 3 expectation(s)"));
  EXPECT_THAT(fails.err, HasSubstr(bad + ":3:5: error: expected culled: taa: pass 'taa' is live"));
  EXPECT_THAT(fails.err, HasSubstr(bad + ":4:5: error: expected memory_at_most: 1 MiB: the plan allocates"));
  EXPECT_THAT(fails.err, ::testing::Not(HasSubstr(":2:5")));

  const std::string malformed = write("malformed.yaml", "expect:\n  - before: [a, b]\n");
  const auto broken = fg("plan " + graph + " --expect " + quoted(malformed));
  EXPECT_EQ(broken.code, 1);
  EXPECT_THAT(broken.err, HasSubstr(malformed + ":2:5: error: unknown expectation 'before'"));
  EXPECT_TRUE(broken.out.empty()) << broken.out;
  const auto missing = fg("plan " + graph + " --expect " + quoted(dir_ + "/none.yaml"));
  EXPECT_EQ(missing.code, 1);
  EXPECT_THAT(missing.err, HasSubstr("none.yaml"));
}

// Each of these turned a CI gate green without checking anything, with the fg before this fix:
// `--expect ''` printed the plan and exited 0; `never_share_memory: [zzz, yyy]` "held"; a second
// `expect:` key dropped a block without a word.
TEST_F(CliExpect, AGateThatChecksNothingIsAnError) {
  const std::string graph = quoted(kDefaultGraph);
  const auto empty = fg("plan " + graph + " --expect ''");
  EXPECT_EQ(empty.code, 2);
  EXPECT_TRUE(empty.out.empty()) << empty.out;
  EXPECT_THAT(empty.err, HasSubstr("--expect: takes the path of an expectations file, not ''"));

  const std::string vacuous = write("vacuous.yaml", "expect:\n  - never_share_memory: [zzz, yyy]\n");
  const auto none = fg("plan " + graph + " --expect " + quoted(vacuous));
  EXPECT_EQ(none.code, 1);
  EXPECT_THAT(none.out, HasSubstr("0 of 1 expectation(s)"));
  EXPECT_THAT(none.err, HasSubstr(vacuous + ":2:5: error: expected never_share_memory: [zzz, yyy]: the graph "
                                            "declares no resource 'zzz' (its resources: depth, normal,"));

  const std::string dup = write("dup.yaml", "expect:\n  - live: taa\nexpect:\n  - culled: taa\n");
  const auto twice = fg("plan " + graph + " --expect " + quoted(dup));
  EXPECT_EQ(twice.code, 1);
  EXPECT_TRUE(twice.out.empty()) << twice.out;
  EXPECT_THAT(twice.err, HasSubstr(dup + ":3:1: error: duplicate key 'expect' (first at line 1)"));

  const std::string prev = write("prev.yaml", "expect:\n  - two_copies: taa_out@prev\n");
  const auto copy = fg("plan " + graph + " --expect " + quoted(prev));
  EXPECT_EQ(copy.code, 1);
  EXPECT_THAT(copy.err, HasSubstr("name the history resource itself, 'taa_out'"));
  EXPECT_THAT(copy.err, ::testing::Not(HasSubstr("@prev@prev")));
}

// Graphs, rules files and `fg cost --measured` files are read as regular files with a limit. The
// fg before this fix blocked forever on a FIFO as the graph or the measurements file, and read a
// link to /dev/zero as a graph or rules file until std::bad_alloc aborted it (exit 134).
TEST_F(CliExpect, InputsThatAreNotRegularFilesAreRefusedNamingThem) {
  const std::string fifo = dir_ + "/pipe.yaml", zero = dir_ + "/zero.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_symlink("/dev/zero", zero);
  const auto graph = fg("plan " + quoted(fifo));
  EXPECT_EQ(graph.code, 1);
  EXPECT_THAT(graph.err, StartsWith(fifo + ": error: cannot read: it is a FIFO (named pipe), not a regular file"));
  const auto zero_graph = fg("validate " + quoted(zero));
  EXPECT_EQ(zero_graph.code, 1);
  EXPECT_THAT(zero_graph.err, StartsWith(zero + ": error: cannot read: it is a character device"));
  const auto rules = fg("plan " + quoted(kDefaultGraph) + " --expect " + quoted(zero));
  EXPECT_EQ(rules.code, 1);
  EXPECT_THAT(rules.err, HasSubstr(zero + ": error: cannot read: it is a character device, not a regular file"));
  EXPECT_THAT(rules.err, HasSubstr("give the path of the expectations file"));
  const auto measured = fg("cost " + quoted(kDefaultGraph) + " --measured " + quoted(fifo));
  EXPECT_EQ(measured.code, 1);
  EXPECT_THAT(measured.err,
              HasSubstr("--measured: " + fifo + ": cannot read: it is a FIFO (named pipe), not a regular file"));
}

}  // namespace cli_test
}  // namespace
}  // namespace fg

namespace fg {
namespace {
namespace cli_test {

TEST_F(Cli, PlanOfTheUpscaledGraphNamesBothSizes) {
  const auto r = fg("plan " + quoted(std::string(FG_SOURCE_DIR) + "/graphs/upscale.yaml") + " --json --size 1280x720");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j["output_size"], json::array({1280, 720}));
  EXPECT_EQ(j["render_size"], json::array({853, 480}));
  for (const auto& res : j["resources"]) {
    if (res["name"] == "ssr_hit") {
      EXPECT_EQ(res["extent"], json::array({853, 480}));
    }
    if (res["name"] == "dof_out") {
      EXPECT_EQ(res["extent"], json::array({1280, 720}));
    }
  }
}

TEST_F(Cli, TheRenderScaleKnobIsCheckedBeforeAnythingRuns) {
  const std::string graph = quoted(std::string(FG_SOURCE_DIR) + "/graphs/taa_upscale.yaml");
  const auto zero = fg("bench " + graph + " --sweep graph.render_scale=0,1 --out " + quoted(dir_ + "/b"));
  EXPECT_EQ(zero.code, 2) << zero.err;
  EXPECT_THAT(zero.err, HasSubstr("the render scale must be a number in (0, 4]"));
  const auto other = fg("bench " + graph + " --sweep graph.scale=1 --out " + quoted(dir_ + "/b"));
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_THAT(other.err, HasSubstr("the graph's own knob is `graph.render_scale`"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/b"));
}

}  // namespace cli_test
}  // namespace
}  // namespace fg
