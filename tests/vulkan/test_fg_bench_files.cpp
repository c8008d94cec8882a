// What `fg bench` and `fg tune` do with the files around them, through the command line at
// 64x36 on the cost model (no test here looks at a time): a folder fg did not make, paths of the
// wrong kind, a results.jsonl cut short, crafted or another configuration's, a scene edited
// between runs, grids too large to run, a long resume, and the messages for bad values.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {
namespace fg_bench_files_test {

namespace fs = std::filesystem;

const std::string kFg = std::string(FG_BINARY_DIR) + "/fg";
const std::string kGraphs = std::string(FG_SOURCE_DIR) + "/graphs/";
const std::string kSmall = " --size 64x36 --frames 4 --camera static --time model --reference ssaa:4 ";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

int sh(const std::string& cmd, std::string* out = nullptr) {
  const std::string log = ::testing::TempDir() + "fg_bench_files_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  const int status = std::system(("(" + cmd + ") > " + log + " 2>&1").c_str());
  if (out) *out = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fresh_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "fg_bench_files_" + name;
  fs::remove_all(d);
  return d;
}

std::string bench(const std::string& graph = "taa_only.yaml") { return kFg + " bench " + kGraphs + graph + kSmall; }

std::vector<nlohmann::json> log_lines(const std::string& dir) {
  std::vector<nlohmann::json> out;
  std::ifstream in(dir + "/results.jsonl");
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line, nullptr, false));
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
  }
  return out;
}

// A folder fg did not make is refused, naming what it holds; --force writes fg's files beside the
// user's, and even --force --fresh removes only fg's own.
TEST(FgBenchFiles, AFolderFgDidNotMakeIsRefusedUnlessForced) {
  const std::string out = fresh_dir("users");
  fs::create_directories(out + "/crops");
  write_text(out + "/notes.txt", "mine");
  write_text(out + "/crops/keep.png", "not a png of fg's");
  write_text(out + "/results.csv", "my,own,csv\n");
  std::string log;
  EXPECT_EQ(sh(bench() + "--out " + out, &log), 2) << log;
  EXPECT_NE(log.find("was not made by fg"), std::string::npos) << log;
  EXPECT_NE(log.find("'crops'"), std::string::npos) << "names the first entry: " << log;
  EXPECT_NE(log.find("--force"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out + "/run.txt"));
  EXPECT_FALSE(fs::exists(out + "/references")) << "refused before anything was written";
  EXPECT_EQ(read_text(out + "/results.csv"), "my,own,csv\n");

  ASSERT_EQ(sh(bench() + "--force --out " + out, &log), 0) << log;
  EXPECT_EQ(read_text(out + "/notes.txt"), "mine");
  EXPECT_EQ(read_text(out + "/crops/keep.png"), "not a png of fg's");
  EXPECT_NE(read_text(out + "/results.csv").find("combination,camera"), std::string::npos) << "fg's file is replaced";
  ASSERT_EQ(sh(bench() + "--camera rotating --force --fresh --out " + out, &log), 0) << log;
  EXPECT_EQ(read_text(out + "/crops/keep.png"), "not a png of fg's") << "never a recursive delete";
  EXPECT_EQ(read_text(out + "/notes.txt"), "mine");
  // Now it is fg's folder: no --force needed.
  EXPECT_EQ(sh(bench() + "--camera rotating --out " + out, &log), 0) << log;
  EXPECT_NE(log.find("resuming: 2 measurement(s)"), std::string::npos) << log;
}

// Each path fg writes must be of the kind it writes; a wrong one is an error naming it before
// the device is opened, not a silent skip or an abort after the measurements.
TEST(FgBenchFiles, PathsOfTheWrongKindAreRefusedBeforeMeasuring) {
  struct Case {
    std::string path;
    bool dir;  // made as a folder (else as a file)
    bool tune;
  };
  for (const Case& c : {Case{"results.jsonl", true, false}, Case{"plots", false, false}, Case{"crops", false, false},
                        Case{"report.html", true, false}, Case{"tuned.yaml", true, true}}) {
    SCOPED_TRACE(c.path);
    const std::string out = fresh_dir("kinds");
    fs::create_directories(out);
    if (c.dir)
      fs::create_directories(out + "/" + c.path + "/inside");
    else
      write_text(out + "/" + c.path, "a file");
    const std::string cmd = c.tune ? kFg + " tune " + kGraphs + "taa_only.yaml" + kSmall +
                                         "--knob taa.history_filter --budget-ms 100 --force --out " + out
                                   : bench() + "--force --out " + out;
    std::string log;
    EXPECT_EQ(sh(cmd, &log), 1) << log;
    EXPECT_NE(log.find(out + "/" + c.path), std::string::npos) << "the error names the path: " << log;
    EXPECT_EQ(log.find("terminate"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out + "/references")) << "refused before any reference was rendered";
    EXPECT_FALSE(fs::exists(out + "/run.txt"));
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_TRUE(e.path().filename() == c.path) << "left behind: " << e.path();
  }
}

// A record cut mid-line by a kill is dropped and the file cut back to its last whole line, so
// the next record starts a line of its own.
TEST(FgBenchFiles, ALineCutShortIsDroppedAndTheFileCutBack) {
  const std::string out = fresh_dir("cut");
  const std::string cmd = bench() + "--sweep taa.blend=0.05,0.2 --out " + out;
  std::string log;
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  const std::string whole = read_text(out + "/results.jsonl");
  const std::size_t first = whole.find('\n');
  ASSERT_NE(first, std::string::npos);
  write_text(out + "/results.jsonl", whole.substr(0, first + 1 + (whole.find('\n', first + 1) - first) / 2));
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_NE(log.find("resuming: 1 measurement(s)"), std::string::npos) << log;
  EXPECT_NE(log.find("cut short"), std::string::npos) << log;
  const auto lines = log_lines(out);
  ASSERT_EQ(lines.size(), 3u) << read_text(out + "/results.jsonl");
  for (const auto& j : lines) EXPECT_FALSE(j.is_discarded()) << "every line is one whole record";
}

// Crop paths are fg's own: a crafted record naming another file does not get it into the report.
TEST(FgBenchFiles, CropsAreFgsOwnNeverReadFromTheLog) {
  const std::string out = fresh_dir("crafted");
  const std::string cmd = bench() + "--out " + out;
  std::string log;
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  const std::string secret = "a secret the report must never hold, long enough to be found in base64";
  write_text(fs::path(out).parent_path().string() + "/fg_bench_files_secret.txt", secret);
  auto lines = log_lines(out);
  ASSERT_EQ(lines.size(), 1u);
  lines[0]["crops"] = {"../../fg_bench_files_secret.txt", "../../fg_bench_files_secret.txt", "/etc/passwd"};
  write_text(out + "/results.jsonl", lines[0].dump() + "\n");
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_NE(log.find("resuming: 1 measurement(s)"), std::string::npos) << log;
  const std::string html = read_text(out + "/report.html");
  EXPECT_EQ(html.find(base64(secret).substr(0, 40)), std::string::npos) << "the crafted path was inlined";
  EXPECT_EQ(html.find(base64(read_text("/etc/passwd")).substr(0, 16)), std::string::npos);
  const auto doc = nlohmann::json::parse(read_text(out + "/results.json"));
  ASSERT_EQ(doc["results"][0]["crops"].size(), 3u);
  for (const auto& c : doc["results"][0]["crops"]) {
    EXPECT_EQ(c.get<std::string>().find('/'), std::string::npos) << c;
    EXPECT_TRUE(fs::is_regular_file(out + "/crops/" + c.get<std::string>())) << c;
  }
}

// Another configuration's results.jsonl under this run.txt is not taken for this one's.
TEST(FgBenchFiles, AnotherConfigurationsLogIsNotResumed) {
  const std::string a = fresh_dir("config_a"), b = fresh_dir("config_b");
  std::string log;
  ASSERT_EQ(sh(bench() + "--out " + a, &log), 0) << log;
  ASSERT_EQ(sh(bench() + "--camera-speed 2 --out " + b, &log), 0) << log;
  fs::copy_file(a + "/results.jsonl", b + "/results.jsonl", fs::copy_options::overwrite_existing);
  ASSERT_EQ(sh(bench() + "--camera-speed 2 --out " + b, &log), 0) << log;
  EXPECT_EQ(log.find("resuming"), std::string::npos) << log;
  EXPECT_NE(log.find("1 record(s) of another configuration"), std::string::npos) << log;
  const auto lines = log_lines(b);
  ASSERT_EQ(lines.size(), 1u) << "only this configuration's record is left";
  EXPECT_NE(lines[0]["run"], log_lines(a)[0]["run"]);
}

// The run's identity and the references' cache key are the scene's content, not its path.
TEST(FgBenchFiles, TheSceneIsIdentifiedByItsContent) {
  const std::string dir = fresh_dir("scene");
  fs::create_directories(dir);
  const std::string scene = dir + "/scene.gltf", out = dir + "/out";
  fs::copy_file(std::string(FG_SOURCE_DIR) + "/tests/data/gltf/two_boxes.gltf", scene);
  const std::string cmd = bench() + "--scene " + scene + " --out " + out;
  std::string log;
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_NE(log.find("1 rendered, 0 from the cache"), std::string::npos) << log;
  auto gltf = nlohmann::json::parse(read_text(scene));
  gltf["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.1, 0.8, 0.1, 1.0};
  write_text(scene, gltf.dump(1));
  ASSERT_EQ(sh(cmd, &log), 2) << "another scene is another configuration: " << log;
  ASSERT_EQ(sh(cmd + " --fresh", &log), 0) << log;
  EXPECT_EQ(log.find("resuming"), std::string::npos) << log;
  EXPECT_NE(log.find("1 rendered, 0 from the cache"), std::string::npos) << "no stale reference: " << log;
}

// Grids are counted, cameras included, and refused before any folder or device is touched.
TEST(FgBenchFiles, GridsAreCountedAndRefusedBeforeAnythingIsTouched) {
  auto values = [](double lo, double step) {
    std::string s;
    for (int i = 0; i < 60; ++i) s += (i ? "," : "") + std::to_string(lo + step * i).substr(0, 6);
    return s;
  };
  const std::string out = fresh_dir("grid");
  std::string log;
  // Four sweeps of 60 values: 13 million combinations.
  EXPECT_EQ(sh(kFg + " bench " + kGraphs + "taa_only.yaml --sweep taa.blend=" + values(0.01, 0.01) +
                   " --sweep taa.history_sharpness=" + values(0, 0.01) + " --sweep taa.motion_blend=" +
                   values(0, 0.01) + " --sweep taa.variance_gamma=" + values(0.25, 0.05) + " --out " + out,
               &log),
            2)
      << log;
  EXPECT_NE(log.find("12960001 combinations"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  // 3601 combinations fit alone, but not on three camera paths.
  EXPECT_EQ(sh(bench() + "--sweep taa.blend=" + values(0.01, 0.01) + " --sweep taa.history_sharpness=" +
                   values(0, 0.01) + " --camera rotating --camera panning --out " + out,
               &log),
            2)
      << log;
  EXPECT_NE(log.find("3601 combinations x 3 camera paths"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out)) << "no run.txt, results.jsonl or references/ left behind";
}

// A resume of a few hundred measurements replays them in one pass and writes the report once.
TEST(FgBenchFiles, AResumeReplaysOnceAndWritesTheReportOnce) {
  const std::string out = fresh_dir("replay");
  std::string log;
  ASSERT_EQ(sh(bench() + "--out " + out, &log), 0) << log;
  const auto seed = log_lines(out);
  ASSERT_EQ(seed.size(), 1u);
  std::string values, text = seed[0].dump() + "\n";
  for (int i = 0; i < 300; ++i) {
    const std::string v = std::to_string(0.0105 + 0.003 * i).substr(0, 6);
    values += (i ? "," : "") + v;
    auto j = seed[0];
    j["combination"] = "taa.blend=" + v;
    j["settings"] = {{{"pass", "taa"}, {"param", "blend"}, {"value", v}}};
    text += j.dump() + "\n";
  }
  write_text(out + "/results.jsonl", text);
  ASSERT_EQ(
      sh(kFg + " -v bench " + kGraphs + "taa_only.yaml" + kSmall + "--sweep taa.blend=" + values + " --out " + out,
         &log),
      0)
      << log.substr(0, 4000);
  EXPECT_NE(log.find("resuming: 301 measurement(s)"), std::string::npos) << log.substr(0, 4000);
  std::size_t writes = 0;
  for (std::size_t at = log.find("writing the report"); at != std::string::npos;
       at = log.find("writing the report", at + 1))
    ++writes;
  EXPECT_EQ(writes, 1u) << "the report is written once, after the replay";
  EXPECT_EQ(nlohmann::json::parse(read_text(out + "/results.json"))["results"].size(), 301u);
  EXPECT_EQ(log_lines(out).size(), 301u) << "nothing measured again";
}

// SIGTERM once the replay has begun: exit 143, the log and the report still whole.
TEST(FgBenchFiles, ASignalDuringTheReplayExitsWithValidFiles) {
  const std::string out = fresh_dir("replay_signal");
  std::string log;
  ASSERT_EQ(sh(bench() + "--out " + out, &log), 0) << log;
  const auto seed = log_lines(out);
  ASSERT_EQ(seed.size(), 1u);
  std::string values, text = seed[0].dump() + "\n";
  for (int i = 0; i < 900; ++i) {
    const std::string v = std::to_string(0.0105 + 0.001 * i).substr(0, 6);
    values += (i ? "," : "") + v;
    auto j = seed[0];
    j["combination"] = "taa.blend=" + v;
    j["settings"] = {{{"pass", "taa"}, {"param", "blend"}, {"value", v}}};
    text += j.dump() + "\n";
  }
  write_text(out + "/results.jsonl", text);
  // One more value than the log holds: the run cannot end before it is measured.
  const std::string cmd = bench() + "--sweep taa.blend=" + values + ",0.95 --out " + out;
  const std::string progress = ::testing::TempDir() + "fg_bench_files_replay_signal.err";
  const int rc = sh(cmd + " 2> " + progress + " & pid=$!; for i in $(seq 600); do grep -q resuming " + progress +
                        " 2>/dev/null && break; sleep 0.01; done; kill -TERM $pid; wait $pid",
                    &log);
  EXPECT_EQ(rc, 143) << read_text(progress).substr(0, 2000);
  EXPECT_NE(read_text(progress).find("interrupted"), std::string::npos) << read_text(progress).substr(0, 2000);
  EXPECT_EQ(read_text(out + "/results.jsonl"), text) << "the log is left as it was";
  const auto doc = nlohmann::json::parse(read_text(out + "/results.json"), nullptr, false);
  EXPECT_FALSE(doc.is_discarded()) << "the report is whole";
}

TEST(FgBenchFiles, BadValuesGetClearMessages) {
  const std::string out = fresh_dir("messages");
  std::string log;
  EXPECT_EQ(sh(kFg + " tune " + kGraphs + "taa_only.yaml --budget-ms 0 --out " + out, &log), 2) << log;
  EXPECT_NE(log.find("positive"), std::string::npos) << log;
  EXPECT_FALSE(std::regex_search(log, std::regex("[0-9]{30}"))) << "no 309-digit range: " << log;
  EXPECT_EQ(sh(kFg + " bench " + kGraphs + "taa_only.yaml --sweep taa.blend=0.1,1e999 --out " + out, &log), 2) << log;
  EXPECT_NE(log.find("1e999 is beyond the range of a double"), std::string::npos) << log;
  EXPECT_EQ(log.find("got a string"), std::string::npos) << log;
  // A plugin's type without the plugin.
  const std::string graph = fresh_dir("plugin_graph") + ".yaml";
  std::string text = read_text(kGraphs + "taa_only.yaml");
  text.replace(text.find("type: tonemap"), 13, "type: example.tonemap_reinhard");
  write_text(graph, text);
  EXPECT_EQ(sh(kFg + " bench " + graph + kSmall + "--out " + out, &log), 1) << log;
  EXPECT_NE(log.find("--plugin"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  // The README gives --rounds the range the command line takes.
  ASSERT_EQ(sh(kFg + " tune --help", &log), 0) << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("--rounds[\\s\\S]*?(\\d+)\\.\\.(\\d+)"))) << log;
  const std::string readme = read_text(std::string(FG_SOURCE_DIR) + "/README.md");
  EXPECT_NE(readme.find("(`--rounds`, " + m[1].str() + " to " + m[2].str() + ","), std::string::npos)
      << "README and fg tune --help disagree on --rounds " << m[1] << ".." << m[2];
}

// tuned.yaml is the source's text with the chosen values edited in: its comments stay. (An
// impossible budget offers the fastest graph, which changes a param.)
TEST(FgBenchFiles, TunedYamlKeepsTheGraphsComments) {
  const std::string out = fresh_dir("tuned");
  std::string log;
  ASSERT_EQ(sh(kFg + " tune " + kGraphs + "taa_only.yaml" + kSmall +
                   "--knob taa.history_filter --knob taa.rectification --budget-ms 0.000001 --out " + out,
               &log),
            3)
      << log;
  const std::string tuned = read_text(out + "/tuned.yaml"), source = read_text(kGraphs + "taa_only.yaml");
  EXPECT_NE(tuned.find("# Temporal anti-aliasing alone on graph-owned history"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("# fg tune: history_filter was catmull_rom;"), std::string::npos) << tuned;
  EXPECT_NE(tuned.find("    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }\n"),
            std::string::npos)
      << "the rest of the file as written: " << tuned;
  EXPECT_FALSE(fs::exists(out + "/.tuned.check.yaml"));

  // Block-style params with comments of their own: a value edited in place, a param added.
  std::string block = source;
  const std::string flow = "    params: { history_filter: catmull_rom, rectification: variance_clip, blend: 0.1 }\n";
  ASSERT_NE(block.find(flow), std::string::npos);
  block.replace(block.find(flow), flow.size(),
                "    params:\n      # the filter\n      history_filter: catmull_rom  # as shipped\n");
  const std::string graph = fresh_dir("tuned_block") + ".yaml", out2 = fresh_dir("tuned_block");
  write_text(graph, block);
  ASSERT_EQ(sh(kFg + " tune " + graph + kSmall +
                   "--knob taa.history_filter --knob taa.rectification --budget-ms 0.000001 "
                   "--out " +
                   out2,
               &log),
            3)
      << log;
  const std::string tuned2 = read_text(out2 + "/tuned.yaml");
  EXPECT_EQ(log.find("re-emitted"), std::string::npos) << log;
  EXPECT_NE(tuned2.find("      # the filter\n"), std::string::npos) << tuned2;
  EXPECT_NE(tuned2.find("      history_filter: bilinear  # as shipped\n"), std::string::npos) << tuned2;
  EXPECT_NE(tuned2.find("      # fg tune: rectification was variance_clip;"), std::string::npos) << tuned2;
}

}  // namespace fg_bench_files_test
}  // namespace
