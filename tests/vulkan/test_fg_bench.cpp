// `fg bench` and `fg tune` through the command line, on small sizes and few frames, with the
// validation layer on: what they measure, what they write (the report opened in headless
// Chromium), how an interrupted run resumes, and what tuning picks under generous, tight and
// impossible budgets. No test here compares measured times: those that look at times use the
// cost model (--time model), the same on every run; the measured ones check what the rounds
// are, never what they took.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"

namespace {
namespace fg_bench_test {

const std::string kFg = std::string(FG_BINARY_DIR) + "/fg";
const std::string kGraphs = std::string(FG_SOURCE_DIR) + "/graphs/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs a shell command line; its exit status (-1 when it did not exit), its output in `out`.
int sh(const std::string& cmd, std::string* out = nullptr) {
  const std::string log =
      ::testing::TempDir() + "fg_bench_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  const int status = std::system(("(" + cmd + ") > " + log + " 2>&1").c_str());
  if (out) *out = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + name;
  std::filesystem::remove_all(d);
  return d;
}

nlohmann::json results(const std::string& dir) { return nlohmann::json::parse(read_text(dir + "/results.json")); }

const nlohmann::json* score(const nlohmann::json& result, const std::string& reference) {
  for (const auto& s : result["scores"])
    if (s["reference"] == reference) return &s;
  return nullptr;
}

// The error fg tune minimises: the mean FLIP over the ground truths (one camera path here).
double error_of(const nlohmann::json& result) {
  double sum = 0;
  int n = 0;
  for (const auto& s : result["scores"])
    if (s["flip"].is_number()) sum += s["flip"].get<double>(), ++n;
  return n ? sum / n : NAN;
}

const nlohmann::json* find_result(const nlohmann::json& doc, const std::string& combination) {
  for (const auto& r : doc["results"])
    if (r["combination"] == combination) return &r;
  return nullptr;
}

const std::string kTaaSweep = "bench " + kGraphs +
                              "taa_only.yaml --sweep taa.history_filter --sweep taa.blend=0.05,0.2 --size 96x54 "
                              "--frames 6 --camera rotating --validate --time model";

TEST(FgBench, SweepMeasuresEveryCombinationAgainstTheSupersampledReference) {
  const std::string out = fresh_dir("fg_bench_sweep");
  std::string log;
  ASSERT_EQ(sh(kFg + " " + kTaaSweep + " --out " + out, &log), 0) << log;
  const auto doc = results(out);
  // The graph as written, then 2 filters x 2 blends.
  ASSERT_EQ(doc["results"].size(), 5u) << doc.dump(1);
  EXPECT_EQ(doc["results"][0]["combination"], "as written");
  ASSERT_NE(find_result(doc, "taa.history_filter=bilinear taa.blend=0.05"), nullptr);
  ASSERT_NE(find_result(doc, "taa.history_filter=catmull_rom taa.blend=0.2"), nullptr);
  EXPECT_EQ(doc["references"], nlohmann::json::array({"ssaa:64"})) << "auto picks supersampling for TAA";
  EXPECT_EQ(doc["time"], "model navi21");
  EXPECT_GT(doc["copy_ms"].get<double>(), 0.0) << "the modelled copy";
  for (const auto& r : doc["results"]) {
    SCOPED_TRACE(r["combination"].get<std::string>());
    EXPECT_GT(r["frame_ms"].get<double>(), 0.0);
    bool taa = false;
    double sum = 0;
    for (const auto& p : r["passes"]) {
      sum += p["ms"].get<double>();
      if (p["pass"] == "taa") {
        taa = true;
        EXPECT_GT(p["copy_ratio"].get<double>(), 0.0);
      }
    }
    EXPECT_TRUE(taa);
    EXPECT_NEAR(r["frame_ms"].get<double>(), sum, 1e-9 * sum) << "the frame is the sum of the passes' times";
    EXPECT_EQ(r["frame_ms_interval"][0], r["frame_ms"]) << "a modelled time has no spread";
    EXPECT_EQ(r["frame_ms_interval"][1], r["frame_ms"]);
    EXPECT_EQ(r["rounds"].size(), 1u);
    EXPECT_GT(r["memory_bytes"].get<double>(), 0.0);
    const auto* s = score(r, "ssaa:64");
    ASSERT_NE(s, nullptr);
    EXPECT_EQ((*s)["resource"], "ldr");
    EXPECT_GT((*s)["psnr_db"].get<double>(), 20.0);
    EXPECT_LT((*s)["psnr_db"].get<double>(), 60.0);
    EXPECT_GT((*s)["flip"].get<double>(), 0.0);
    EXPECT_LT((*s)["flip"].get<double>(), 0.2);
    EXPECT_TRUE((*s)["temporal_error"].is_number()) << "a moving path has a temporal score";
    EXPECT_EQ((*s)["pixel_share"].get<double>(), 1.0) << "no reflections: every pixel is scored";
    EXPECT_EQ(r["crops"].size(), 3u);
    for (const auto& c : r["crops"]) EXPECT_TRUE(std::filesystem::exists(out + "/crops/" + c.get<std::string>()));
  }
  // Different settings, different outputs: the sweep reached the pass.
  EXPECT_NE((*score(*find_result(doc, "taa.history_filter=bilinear taa.blend=0.05"), "ssaa:64"))["psnr_db"],
            (*score(*find_result(doc, "taa.history_filter=catmull_rom taa.blend=0.2"), "ssaa:64"))["psnr_db"]);
  // One CSV line per combination and camera, under a header.
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_EQ(csv.rfind("combination,camera,time,rounds,frame_ms,frame_ms_lo,frame_ms_hi,", 0), 0u);
  // The modelled trade: the bilinear history filter costs less than Catmull-Rom at the same blend.
  auto taa_ms = [&](const std::string& combination) {
    for (const auto& p : (*find_result(doc, combination))["passes"])
      if (p["pass"] == "taa") return p["ms"].get<double>();
    return std::nan("");
  };
  EXPECT_LT(taa_ms("taa.history_filter=bilinear taa.blend=0.05"),
            taa_ms("taa.history_filter=catmull_rom taa.blend=0.05"));
  EXPECT_TRUE(std::filesystem::exists(out + "/plots/frame.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/plots/pass_taa.png"));
}

// The scoring itself: a graph that renders exactly the ground truth scores perfectly, and TAA at
// rest beats the aliased frame against 64 samples per pixel, as the TAA study measures.
TEST(FgBench, TheGroundTruthScoresPerfectlyAndTaaBeatsTheAliasedFrameAtRest) {
  const std::string plain = fresh_dir("fg_bench_plain_graph") + ".yaml";
  {
    std::ofstream f(plain);
    f << "framegraph: 1\nresources:\n  depth: { format: d32f }\n  normal: { format: rgba16f }\n"
         "  albedo: { format: rgba8 }\n  hdr: { format: rgba16f }\n  ldr: { format: rgba8 }\npasses:\n"
         "  - { name: gbuffer, type: scene.gbuffer, params: { jitter: false },\n"
         "      outputs: { depth: depth, normal: normal, albedo: albedo } }\n"
         "  - { name: lighting, type: scene.lighting, inputs: { depth: depth, normal: normal, albedo: albedo },\n"
         "      outputs: { color: hdr } }\n"
         "  - { name: tonemap, type: tonemap, inputs: { color: hdr }, outputs: { color: ldr } }\n"
         "outputs: [ ldr ]\n";
  }
  std::string log;
  const std::string exact = fresh_dir("fg_bench_exact");
  ASSERT_EQ(sh(kFg + " bench " + plain + " --reference ssaa:1 --size 96x54 --frames 4 --camera static --repeat 1 --out " + exact,
               &log),
            0)
      << log;
  const auto e = results(exact)["results"][0];
  EXPECT_TRUE(e["scores"][0]["psnr_db"].is_null() || e["scores"][0]["psnr_db"].get<double>() > 90.0) << e.dump(1);
  EXPECT_LT(e["scores"][0]["flip"].get<double>(), 1e-6) << "one sample at the pixel centre is the unjittered frame";

  const std::string aliased = fresh_dir("fg_bench_aliased"), taa = fresh_dir("fg_bench_taa_rest");
  const std::string common = " --size 160x90 --frames 24 --camera static --reference ssaa:64 --repeat 1 --out ";
  ASSERT_EQ(sh(kFg + " bench " + plain + common + aliased, &log), 0) << log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs + "taa_only.yaml" + common + taa, &log), 0) << log;
  const double psnr_aliased = results(aliased)["results"][0]["scores"][0]["psnr_db"].get<double>();
  const double psnr_taa = results(taa)["results"][0]["scores"][0]["psnr_db"].get<double>();
  // The TAA study measures +6.3 dB at 320x180; allow for the smaller image.
  EXPECT_GT(psnr_taa, psnr_aliased + 3.0) << psnr_taa << " against " << psnr_aliased;
}

// The default graph with its probe: the mirror scores composite's blend of SSR and the probe,
// which covers the whole floor, and raises both scores well above the same graph without it
// (at 96x54: 26.6 against 19.3 dB over the present mask, 25.7 against 10.8 dB over the floor).
TEST(FgBench, TheDefaultGraphsProbeFillsTheFloorWhereSsrMisses) {
  const std::string with = fresh_dir("fg_bench_probe"), without = fresh_dir("fg_bench_no_probe");
  const std::string common = " --size 96x54 --frames 6 --camera static --reference mirror --time model --out ";
  std::string log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs + "default.yaml" + common + with, &log), 0) << log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs + "no_probe.yaml" + common + without, &log), 0) << log;
  const auto a = results(with), b = results(without);
  const auto* p = score(a["results"][0], "mirror");
  const auto* n = score(b["results"][0], "mirror");
  ASSERT_TRUE(p && n);
  EXPECT_EQ((*p)["resource"], "reflection_blend");
  EXPECT_EQ((*n)["resource"], "reflection");
  EXPECT_DOUBLE_EQ((*p)["coverage"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ((*p)["whole_floor_coverage"].get<double>(), 1.0);
  EXPECT_LT((*n)["whole_floor_coverage"].get<double>(), 0.6);
  EXPECT_GT((*p)["psnr_db"].get<double>(), (*n)["psnr_db"].get<double>() + 4.0) << *p << " against " << *n;
  EXPECT_GT((*p)["whole_floor_psnr_db"].get<double>(), (*n)["whole_floor_psnr_db"].get<double>() + 10.0)
      << *p << " against " << *n;
  EXPECT_LT((*p)["whole_floor_flip"].get<double>(), (*n)["whole_floor_flip"].get<double>() / 2.0);
}

// The default graph without its probe: the lens reference (it has depth of field) for the output,
// scored away from the reflections the reference lacks, and the mirror for the reflection term,
// split into coverage and accuracy where the reflection is confident. The sweep's 64 is the
// graph's own value: that combination and the graph as written are one row, measured once.
TEST(FgBench, AutoPicksLensAndMirrorForTheDefaultGraph) {
  const std::string out = fresh_dir("fg_bench_default");
  std::string log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs +
                   "no_probe.yaml --sweep ssr.max_steps=8,64 --size 96x54 --frames 6 --camera static "
                   "--validate --time model --out " +
                   out,
               &log),
            0)
      << log;
  const auto doc = results(out);
  EXPECT_EQ(doc["references"], nlohmann::json::array({"lens:64", "mirror"}));
  ASSERT_EQ(doc["results"].size(), 2u) << "the graph as written and max_steps=64 are the same graph";
  EXPECT_EQ(doc["results"][0]["combination"], "as written");
  EXPECT_EQ(doc["results"][0]["same_graph_as"], nlohmann::json::array({"ssr.max_steps=64"}));
  for (const auto& r : doc["results"]) {
    const auto* lens = score(r, "lens:64");
    const auto* mirror = score(r, "mirror");
    ASSERT_TRUE(lens && mirror);
    EXPECT_GT((*lens)["pixel_share"].get<double>(), 0.1);
    EXPECT_LT((*lens)["pixel_share"].get<double>(), 1.0) << "reflective pixels are left out of the output's score";
    EXPECT_EQ((*mirror)["resource"], "reflection");
    EXPECT_GT((*mirror)["pixel_share"].get<double>(), 0.02) << "the mirror floor is in view";
    EXPECT_TRUE((*lens)["temporal_error"].is_null()) << "a still camera has no temporal score";
    const double coverage = (*mirror)["coverage"].get<double>();
    EXPECT_GT(coverage, 0.0);
    EXPECT_LE(coverage, 1.0);
    // Where the reflection is confident, its colour over its confidence is closer to the mirror
    // than the whole mask is with the misses black.
    EXPECT_GT((*mirror)["covered_psnr_db"].get<double>(), (*mirror)["psnr_db"].get<double>());
    // The whole floor holds the present mask and the reflections of what is off screen, which
    // SSR misses: more pixels, a lower score with the misses black, less coverage.
    EXPECT_GT((*mirror)["whole_floor_pixel_share"].get<double>(), (*mirror)["pixel_share"].get<double>());
    EXPECT_LT((*mirror)["whole_floor_psnr_db"].get<double>(), (*mirror)["psnr_db"].get<double>());
    EXPECT_LT((*mirror)["whole_floor_coverage"].get<double>(), coverage);
    EXPECT_GT((*mirror)["whole_floor_flip"].get<double>(), (*mirror)["flip"].get<double>());
  }
  // Eight Hi-Z iterations find fewer of the mirror's hits than 64: less coverage, a worse score.
  const auto& few = *score(*find_result(doc, "ssr.max_steps=8"), "mirror");
  const auto& many = *score(*find_result(doc, "as written"), "mirror");
  EXPECT_GT(many["psnr_db"].get<double>(), few["psnr_db"].get<double>() + 1.0) << many << " against " << few;
  EXPECT_GT(many["coverage"].get<double>(), few["coverage"].get<double>());
  // And cost less under the model: the walk's trips are counted.
  auto ssr_ms = [&](const std::string& combination) {
    for (const auto& p : (*find_result(doc, combination))["passes"])
      if (p["pass"] == "ssr") return p["ms"].get<double>();
    return std::nan("");
  };
  EXPECT_LT(ssr_ms("ssr.max_steps=8"), ssr_ms("as written"));
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_NE(csv.find("mirror_coverage,mirror_covered_psnr_db,mirror_covered_flip,mirror_whole_floor_pixel_share,"
                     "mirror_whole_floor_psnr_db"),
            std::string::npos);
}

// Measured time: each combination is timed in every round, the rounds interleaved (A B C, A B
// C), a copy timed before each round; a pass's time is the median over the rounds with its
// interval around it. Only the rounds' structure is checked, never what they took.
TEST(FgBench, MeasuredRoundsAreInterleavedAndCarryAnInterval) {
  const std::string out = fresh_dir("fg_bench_rounds");
  std::string log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs +
                   "taa_only.yaml --sweep taa.blend=0.05,0.2 --size 64x36 --frames 4 --camera static --repeat 3 "
                   "--out " +
                   out,
               &log),
            0)
      << log;
  const auto doc = results(out);
  EXPECT_EQ(doc["time"], "measured");
  EXPECT_EQ(doc["rounds"], 3);
  ASSERT_EQ(doc["results"].size(), 3u);
  for (const auto& r : doc["results"]) {
    SCOPED_TRACE(r["combination"].get<std::string>());
    ASSERT_EQ(r["rounds"].size(), 3u);
    const double ms = r["frame_ms"].get<double>(), lo = r["frame_ms_interval"][0].get<double>(),
                 hi = r["frame_ms_interval"][1].get<double>();
    EXPECT_LE(lo, ms);
    EXPECT_LE(ms, hi);
    for (const auto& round : r["rounds"]) EXPECT_EQ(round["passes_ms"].size(), r["passes"].size());
  }
  // The log: every combination's first round, then the second rounds in the same order, then the third.
  std::vector<std::string> order;
  std::ifstream in(out + "/results.jsonl");
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    order.push_back(j["combination"].get<std::string>() + "/" +
                    (j["record"] == "measurement" ? std::string("1") : std::to_string(j["round"].get<int>() + 1)));
  }
  const std::vector<std::string> want = {"as written/1", "taa.blend=0.05/1", "taa.blend=0.2/1",
                                         "as written/2", "taa.blend=0.05/2", "taa.blend=0.2/2",
                                         "as written/3", "taa.blend=0.05/3", "taa.blend=0.2/3"};
  EXPECT_EQ(order, want);
}

// The report in a real browser: every image (plots and crops) decodes with a non-zero size, and
// the table has one row per combination.
TEST(FgBench, ReportLoadsInHeadlessChromium) {
  const std::string out = fresh_dir("fg_bench_report");
  std::string log;
  ASSERT_EQ(sh(kFg + " " + kTaaSweep + " --out " + out, &log), 0) << log;
  std::string html = read_text(out + "/report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("src=\"plots/"), std::string::npos) << "images are inlined: the report is self-contained";
  // The check runs in the page once it has loaded; its verdict replaces the title.
  const std::string probe =
      "<script>window.addEventListener('load', function() {"
      "var imgs = Array.from(document.images);"
      "var bad = imgs.filter(function(i) { return !i.complete || i.naturalWidth === 0 || i.naturalHeight === 0; });"
      "var plots = document.querySelectorAll('img.plot').length;"
      "var rows = document.querySelectorAll('#results tbody tr').length;"
      "document.title = 'CHECK images=' + imgs.length + ' broken=' + bad.length + ' plots=' + plots + "
      "' rows=' + rows + ' END';});</script>";
  const auto end = html.rfind("</body>");
  ASSERT_NE(end, std::string::npos);
  html.insert(end, probe);
  const std::string page = out + "/report_probe.html";
  {
    std::ofstream f(page, std::ios::binary);
    f << html;
  }
  std::string dom;
  const int rc = sh("command -v chromium >/dev/null || { echo 'chromium is not installed (tools/setup.sh installs it)';"
                    " exit 97; }; timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
                    "--user-data-dir=" + out + "/chromium-profile --virtual-time-budget=10000 --dump-dom file://" + page +
                    " 2>/dev/null",
                    &dom);
  ASSERT_NE(rc, 97) << dom;
  ASSERT_EQ(rc, 0) << dom;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("CHECK images=(\\d+) broken=(\\d+) plots=(\\d+) rows=(\\d+) END")))
      << dom.substr(0, 2000);
  const int images = std::stoi(m[1]), broken = std::stoi(m[2]), plots = std::stoi(m[3]), rows = std::stoi(m[4]);
  EXPECT_EQ(broken, 0);
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(plots, 2) << "the whole frame and the swept pass";
  EXPECT_EQ(images, plots + 3 * rows) << "each row shows output, reference and error map";
}

// Ctrl-C mid-run leaves valid results; the same command resumes and measures only what is left.
TEST(FgBench, AnInterruptedRunLeavesValidResultsAndResumes) {
  const std::string out = fresh_dir("fg_bench_resume");
  const std::string cmd = kFg + " " + kTaaSweep + " --out " + out;
  std::string log;
  // Start, wait for the first measurement to land, then interrupt it.
  const int rc = sh(cmd + " & pid=$!; for i in $(seq 600); do [ -s " + out +
                        "/results.jsonl ] && break; sleep 0.05; done; kill -INT $pid; wait $pid",
                    &log);
  ASSERT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  const auto partial = results(out);  // parses: written whole after each measurement
  const std::size_t done = partial["results"].size();
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 5u);
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_NE(log.find("resuming: " + std::to_string(done) + " measurement(s)"), std::string::npos) << log;
  EXPECT_EQ(results(out)["results"].size(), 5u);
  const std::string lines = read_text(out + "/results.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 5) << "nothing measured twice";
  // Another configuration in the same directory is refused, unless asked to start afresh.
  ASSERT_EQ(sh(kFg + " " + kTaaSweep + " --camera static --out " + out, &log), 2) << log;
  EXPECT_NE(log.find("--fresh"), std::string::npos) << log;
  EXPECT_EQ(results(out)["results"].size(), 5u) << "the refused run left the results alone";
}

TEST(FgBench, BadSweepsAreRefusedBeforeAnythingIsWritten) {
  const std::string out = fresh_dir("fg_bench_bad");
  const std::string g = kFg + " bench " + kGraphs + "taa_only.yaml --out " + out + " ";
  const std::map<std::string, std::string> cases = {
      {"--sweep tax.blend=0.1", "unknown pass 'tax'"},
      {"--sweep taa.blend=0.1,7", "outside [0.01, 1]"},
      {"--sweep taa.blendx=0.1", "has no param 'blendx'"},
      {"--sweep taa.luma_weighting", "not a quality knob"},
      {"--sweep gbuffer", "has no quality knobs"},
      {"--sweep taa.blend=0.1,,0.2", "empty value"},
      {"--sweep taa.blend=0.1,0.2,0.1", "lists 0.1 twice"},
      {"--sweep taa.blend=0.1 --sweep taa.blend=0.2", "twice"},
      {"--reference lens:8", "depth-of-field pass"},
      {"--reference ssaa:0", "1..4096"},
      {"--output nope", "'nope'"},
      {"--camera nowhere", "nowhere"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    std::string log;
    const int rc = sh(g + args, &log);
    EXPECT_TRUE(rc == 1 || rc == 2) << rc << "\n" << log;
    EXPECT_NE(log.find(message), std::string::npos) << log;
    EXPECT_FALSE(std::filesystem::exists(out)) << "nothing is written for a refused command";
  }
}

// Tuning TAA's two cost knobs under the cost model on a moving camera: a generous budget takes
// the least error, a tight one a cheaper graph within it, an impossible one is said to be so and
// the fastest graph is offered. The model's times are the same on every run, so the same command
// twice writes the same tuned.yaml. The later runs reuse the first one's measurements.
TEST(FgTune, GenerousTightAndImpossibleBudgets) {
  const std::string out = fresh_dir("fg_tune_taa");
  const std::string cmd = kFg + " tune " + kGraphs +
                          "taa_only.yaml --knob taa.history_filter --knob taa.rectification --size 160x90 --frames 8 "
                          "--camera rotating --validate --time model --out " +
                          out + " --budget-ms ";
  const fg::Registry reg = fg::passes::builtin_registry();
  const std::map<std::string, std::string> written = {{"history_filter", "catmull_rom"},
                                                      {"rectification", "variance_clip"}};
  auto tuned_params = [&]() {
    fg::Diagnostics d;
    auto g = fg::yaml::load_graph_file(out + "/tuned.yaml", reg, d);
    EXPECT_TRUE(g) << d.format();
    std::map<std::string, std::string> params;
    if (g)
      for (const auto& p : g->passes)
        if (p.name == "taa")
          for (const auto& [k, v] : p.params) params[k] = fg::param_to_string(v);
    return params;
  };
  auto label_of = [&](const std::map<std::string, std::string>& params) {
    std::string s;
    for (const auto& [k, was] : written) {
      const auto it = params.find(k);
      if (it == params.end() || it->second == was) continue;
      if (!s.empty()) s += ' ';
      s += "taa." + k + "=" + it->second;
    }
    return s.empty() ? std::string("as written") : s;
  };

  std::string log;
  int rc = sh(cmd + "100000", &log);
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("Meets the budget"), std::string::npos) << log;
  const std::string first = read_text(out + "/tuned.yaml");
  auto doc = results(out);
  ASSERT_EQ(doc["time"], "model navi21") << "the choices below compare times: only modelled ones, never measured";
  ASSERT_GE(doc["results"].size(), 5u) << "the graph as written and every knob value" << doc.dump(1);
  const std::string generous = doc["chosen"];
  double least = INFINITY;
  for (const auto& r : doc["results"]) least = std::min(least, error_of(r));
  EXPECT_EQ(error_of(*find_result(doc, generous)), least) << "a generous budget takes the least error";
  EXPECT_EQ(label_of(tuned_params()), generous) << read_text(out + "/tuned.yaml");
  if (generous != "as written") {
    EXPECT_TRUE(std::regex_search(first, std::regex("# fg tune: \\w+ was ")))
        << "each changed param says what it was and what it measured";
  }
  // The same command again: the same choice, the same file, byte for byte.
  ASSERT_EQ(sh(cmd + "100000 --fresh", &log), 0) << log;
  EXPECT_EQ(read_text(out + "/tuned.yaml"), first);

  // Tight: between the fastest graph's time and the generous choice's.
  double fastest = INFINITY;
  for (const auto& r : doc["results"]) fastest = std::min(fastest, r["frame_ms"].get<double>());
  const double generous_ms = (*find_result(doc, generous))["frame_ms"].get<double>();
  ASSERT_LT(fastest, generous_ms) << "a cheaper setting than the least-error one exists";
  const double budget = 0.5 * (fastest + generous_ms);
  char budget_text[64];
  std::snprintf(budget_text, sizeof budget_text, "%.9g", budget);
  rc = sh(cmd + budget_text, &log);
  EXPECT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("Meets the budget"), std::string::npos) << log;
  doc = results(out);
  const std::string tight = doc["chosen"];
  const auto* t = find_result(doc, tight);
  ASSERT_NE(t, nullptr);
  EXPECT_NE(tight, generous);
  EXPECT_LE((*t)["frame_ms"].get<double>(), budget) << "the choice fits the budget";
  for (const auto& r : doc["results"]) {
    if (r["frame_ms"].get<double>() <= budget) {
      EXPECT_LE(error_of(*t), error_of(r)) << "no graph within the budget has less error: " << r["combination"];
    }
  }
  EXPECT_EQ(label_of(tuned_params()), tight);
  EXPECT_NEAR(doc["budget_ms"].get<double>(), budget, 1e-6 * budget);

  // Impossible.
  rc = sh(cmd + "0.0001", &log);
  EXPECT_EQ(rc, 3) << log;
  EXPECT_NE(log.find("cannot be met"), std::string::npos) << log;
  doc = results(out);
  std::string fastest_label;
  double best = INFINITY;
  for (const auto& r : doc["results"])
    if (r["frame_ms"].get<double>() < best) best = r["frame_ms"].get<double>(), fastest_label = r["combination"];
  EXPECT_EQ(doc["chosen"], fastest_label);
  EXPECT_EQ(label_of(tuned_params()), fastest_label) << "the fastest graph is offered";
}

// The graph's own knob end to end: fg tune searches graph.render_scale on an upscaled graph and
// writes the choice into tuned.yaml's top-level `render_scale:`, with the frame time and error
// it measured, the rest of the file as it was. A generous budget takes the least error, a budget
// that only the lowest scale fits takes that scale.
TEST(FgTune, TheRenderScaleIsTunedAndWrittenAtTheTop) {
  const std::string out = fresh_dir("fg_tune_render_scale");
  const std::string cmd = kFg + " tune " + kGraphs +
                          "taa_upscale.yaml --knob graph.render_scale --size 320x180 --frames 8 --camera translating "
                          "--time model --out " +
                          out + " --budget-ms ";
  const fg::Registry reg = fg::passes::builtin_registry();
  auto tuned_scale = [&]() {
    fg::Diagnostics d;
    auto g = fg::yaml::load_graph_file(out + "/tuned.yaml", reg, d);
    EXPECT_TRUE(g) << d.format();
    return g ? g->render_scale : -1.0f;
  };
  std::string log;
  ASSERT_EQ(sh(cmd + "100000", &log), 0) << log;
  auto doc = results(out);
  ASSERT_EQ(doc["results"].size(), 4u) << "as written (0.667) and 0.5, 0.75, 1" << doc.dump(1);
  double least = INFINITY, cheapest = INFINITY;
  std::string cheapest_label;
  for (const auto& r : doc["results"]) {
    least = std::min(least, error_of(r));
    if (r["frame_ms"].get<double>() < cheapest) cheapest = r["frame_ms"].get<double>(), cheapest_label = r["combination"];
  }
  const std::string generous = doc["chosen"];
  EXPECT_EQ(error_of(*find_result(doc, generous)), least);
  EXPECT_EQ(cheapest_label, "graph.render_scale=0.5") << "the lowest scale costs least under the model";
  const std::string text = read_text(out + "/tuned.yaml");
  if (generous != "as written") {
    EXPECT_FLOAT_EQ(tuned_scale(), std::stof(generous.substr(generous.find('=') + 1))) << text;
    EXPECT_TRUE(std::regex_search(text, std::regex("# fg tune: render_scale was 0.667; frame [0-9.]+ ms \\(was "
                                                   "[0-9.]+\\), FLIP [0-9.]+ \\(was [0-9.]+\\)\n"
                                                   "render_scale: ")))
        << text;
  }
  const std::string source = read_text(std::string(FG_SOURCE_DIR) + "/graphs/taa_upscale.yaml");
  EXPECT_EQ(text.substr(text.find("\nresources:")), source.substr(source.find("\nresources:")))
      << "only the render scale changes";

  // Only the lowest scale fits.
  double second = INFINITY;
  for (const auto& r : doc["results"])
    if (r["combination"] != cheapest_label) second = std::min(second, r["frame_ms"].get<double>());
  char budget[64];
  std::snprintf(budget, sizeof budget, "%.9g", 0.5 * (cheapest + second));
  ASSERT_EQ(sh(cmd + budget, &log), 0) << log;
  EXPECT_EQ(results(out)["chosen"], cheapest_label) << log;
  EXPECT_FLOAT_EQ(tuned_scale(), 0.5f) << read_text(out + "/tuned.yaml");
}

// With measured time the verdict is the re-measured interval's: it says the budget is met only
// when the whole interval is under it. A budget far above any time is met; one far below is not.
TEST(FgTune, AMeasuredVerdictFollowsTheInterval) {
  const std::string out = fresh_dir("fg_tune_measured");
  const std::string cmd =
      kFg + " tune " + kGraphs +
      "dof_only.yaml --knob dof.half_resolution --size 64x36 --frames 4 --repeat 2 --rounds 1 --out " + out +
      " --budget-ms ";
  std::string log;
  ASSERT_EQ(sh(cmd + "1000000", &log), 0) << log;
  EXPECT_NE(log.find("Meets the budget: re-measured"), std::string::npos) << log;
  EXPECT_NE(log.find("95 % interval"), std::string::npos) << log;
  EXPECT_EQ(sh(cmd + "0.000001", &log), 3) << log;
  EXPECT_NE(log.find("cannot be met"), std::string::npos) << log;
}

// Settings and plugins reach bench and tune as they reach fg run.
TEST(FgBench, TakesSetAndPlugins) {
  const std::string out = fresh_dir("fg_bench_set");
  std::string log;
  ASSERT_EQ(sh(kFg + " bench " + kGraphs +
                   "taa_only.yaml --set taa.blend=0.3 --sweep taa.blend=0.3,0.05 --size 64x36 "
                   "--frames 4 --camera static --time model --out " +
                   out,
               &log),
            0)
      << log;
  const auto doc = results(out);
  ASSERT_EQ(doc["results"].size(), 2u) << "--set makes 0.3 the graph's own: the sweep's 0.3 is the graph as written";
  EXPECT_EQ(doc["results"][0]["same_graph_as"], nlohmann::json::array({"taa.blend=0.3"}));
  EXPECT_EQ(sh(kFg + " bench " + kGraphs + "taa_only.yaml --set taa.nope=1 --out " + out + "_bad", &log), 1) << log;
  EXPECT_NE(log.find("nope"), std::string::npos) << log;
  fresh_dir("fg_bench_set_bad");
  fresh_dir("fg_bench_set_plugin");  // a folder an earlier build left is another configuration
  const std::string plugin = std::string(FG_BINARY_DIR) + "/plugins/fg_example_tonemap_reinhard.so";
  EXPECT_EQ(sh(kFg + " bench " + kGraphs + "taa_only.yaml --plugin " + plugin +
                   " --size 64x36 --frames 4 --camera static --time model --out " + out + "_plugin",
               &log),
            0)
      << log;
}

// Ctrl-C while the references are rendered stops there: exit 130, nothing half-written.
TEST(FgBench, AnInterruptDuringTheReferencesExits130) {
  const std::string out = fresh_dir("fg_bench_refs_interrupt");
  const std::string cmd = kFg + " bench " + kGraphs +
                          "taa_only.yaml --size 96x54 --frames 16 --camera rotating "
                          "--reference ssaa:256 --time model --out " +
                          out;
  std::string log;
  const int rc = sh(cmd + " & pid=$!; for i in $(seq 600); do grep -q references " + ::testing::TempDir() +
                        "fg_bench_AnInterruptDuringTheReferencesExits130.log 2>/dev/null && break; sleep 0.05; done; "
                        "kill -INT $pid; wait $pid",
                    &log);
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("interrupted"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(out + "/results.json")) << "no measurement was made";
}

}  // namespace fg_bench_test
}  // namespace
