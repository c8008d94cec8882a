// Hot reload (reload::LiveGraph, GpuGraph::carry_history_from): a graph edited between frames is
// swapped in with its history carried over exactly; a bad edit keeps the last good graph
// rendering and says where the file is wrong; fixing it swaps the fix in. The file is read within
// its limit, only when it changed, and a --shader-source that is no copy of the shaders is refused.
// Validation on.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "framegraph/reload/live_graph.hpp"
#include "framegraph/vk/shader_overrides.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"

namespace {
namespace hot_reload_test {

std::string taa_graph(const std::string& comment, double exposure) {
  return "# " + comment +
         "\nframegraph: 1\nresources:\n  depth: { format: d32f }\n  normal: { format: rgba16f }\n"
         "  albedo: { format: rgba8 }\n  motion: { format: rg16f }\n  hdr: { format: rgba16f }\n"
         "  taa_out: { format: rgba16f, history: true, first_frame: invalid }\n  ldr: { format: rgba8 }\n"
         "passes:\n"
         "  - { name: gbuffer, type: scene.gbuffer, outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion } }\n"
         "  - { name: lighting, type: scene.lighting, inputs: { depth: depth, normal: normal, albedo: albedo }, outputs: { color: hdr } }\n"
         "  - { name: taa, type: taa, inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion }, outputs: { color: taa_out } }\n"
         "  - { name: tonemap, type: tonemap, params: { exposure: " +
         std::to_string(exposure) + " }, inputs: { color: taa_out }, outputs: { color: ldr } }\n"
         "outputs: [ ldr, taa_out ]\n";
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

double mean_byte(const fg::vk::Readback& r) {
  double s = 0;
  for (std::size_t i = 0; i < r.bytes.size(); i += 4) s += r.bytes[i] + r.bytes[i + 1] + r.bytes[i + 2];
  return s / static_cast<double>(r.bytes.size());
}

// What both in-process tests build on: a validating device, the built-in passes, the room on one
// camera path, and options for 96x54 graphs.
struct RoomOnDevice {
  explicit RoomOnDevice(const std::string& camera) : ctx(options()) {
    rt.scene = *fg::scene::make_builtin_scene("room", d);
    rt.path = *fg::scene::camera_path(camera, rt.scene, d);
    opts.compile.output_size = {96, 54};
    opts.runtime = &rt;
  }
  static fg::vk::ContextOptions options() {
    fg::vk::ContextOptions co;
    co.validation = true;
    return co;
  }
  fg::vk::Context ctx;
  const fg::Registry reg = fg::passes::builtin_registry();
  const fg::vk::PassLibrary lib = fg::passes::builtin_pass_library();
  fg::Diagnostics d;
  fg::scene::Runtime rt;
  fg::vk::GpuGraphOptions opts;
};

TEST(HotReload, EditsSwapInWithHistoryCarriedAndABadEditKeepsTheLastGoodGraph) {
  RoomOnDevice setup("rotating");
  auto& [ctx, reg, lib, d, rt, opts] = setup;
  const std::string path = ::testing::TempDir() + "hot_reload_graph.yaml";
  write(path, taa_graph("first", 0.0));

  // The reference: one graph for frames 0..9.
  std::vector<std::uint8_t> continuous;
  fg::GraphDesc desc;
  {
    fg::reload::LiveGraph ref(ctx, path, reg, lib, opts, d);
    ASSERT_TRUE(ref.ok()) << d.format();
    desc = ref.desc();
    fg::vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 10; ++f) run.run_frame(ref.graph(), f);
    continuous = ref.graph().read("taa_out", 9)->bytes;
  }
  // A fresh graph from frame 5 on (no history carried) ends elsewhere, so the check below can fail.
  {
    fg::vk::GpuGraph fresh(ctx, desc, lib, opts, d);
    ASSERT_TRUE(fresh.ok()) << d.format();
    fg::vk::Runner run(ctx);
    for (std::uint64_t f = 5; f < 10; ++f) run.run_frame(fresh, f);
    EXPECT_NE(fresh.read("taa_out", 9)->bytes, continuous);
  }

  fg::reload::LiveGraph live(ctx, path, reg, lib, opts, d);
  ASSERT_TRUE(live.ok()) << d.format();
  fg::vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 5; ++f) run.run_frame(live.graph(), f);
  EXPECT_EQ(live.poll(d), fg::reload::LiveGraph::Result::unchanged);

  // An edit that leaves the graph as it was: swapped in, TAA's history carried, and frame 9 is
  // bit for bit the one graph's.
  write(path, taa_graph("second", 0.0));
  std::vector<std::string> carried;
  ASSERT_EQ(live.poll(d, &carried), fg::reload::LiveGraph::Result::reloaded) << d.format();
  EXPECT_EQ(carried, std::vector<std::string>{"taa_out"});
  for (std::uint64_t f = 5; f < 10; ++f) run.run_frame(live.graph(), f);
  EXPECT_EQ(live.graph().read("taa_out", 9)->bytes, continuous) << "history carried over exactly";
  const double before = mean_byte(*live.graph().read("ldr", 9));

  // A bad edit: the last good graph keeps rendering, and the error says where.
  write(path, taa_graph("third", 0.0) + "passes: [ broken\n");
  fg::Diagnostics bad;
  EXPECT_EQ(live.poll(bad), fg::reload::LiveGraph::Result::failed);
  EXPECT_TRUE(bad.has_errors());
  EXPECT_NE(bad.format().find(path + ":"), std::string::npos) << bad.format();
  run.run_frame(live.graph(), 10);
  EXPECT_EQ(live.poll(bad), fg::reload::LiveGraph::Result::unchanged) << "the same bad text is reported once";
  // A graph that loads but does not build is refused the same way.
  write(path, taa_graph("fourth", 0.0).replace(taa_graph("fourth", 0.0).find("type: taa,"), 10, "type: taax,"));
  fg::Diagnostics unknown;
  EXPECT_EQ(live.poll(unknown), fg::reload::LiveGraph::Result::failed);
  EXPECT_NE(unknown.format().find("unknown type 'taax'"), std::string::npos) << unknown.format();
  run.run_frame(live.graph(), 11);

  // Fixed, one stop brighter: swapped in, history carried, and the picture is brighter.
  write(path, taa_graph("fixed", 1.0));
  ASSERT_EQ(live.poll(d, &carried), fg::reload::LiveGraph::Result::reloaded) << d.format();
  EXPECT_EQ(carried, std::vector<std::string>{"taa_out"});
  run.run_frame(live.graph(), 12);
  EXPECT_GT(mean_byte(*live.graph().read("ldr", 12)), before * 1.15);
  EXPECT_EQ(live.reloads(), 2);

  // A history resource that changes format starts afresh instead.
  std::string other = taa_graph("format", 1.0);
  other.replace(other.find("taa_out: { format: rgba16f"), 26, "taa_out: { format: rgba32f");
  write(path, other);
  ASSERT_EQ(live.poll(d, &carried), fg::reload::LiveGraph::Result::reloaded) << d.format();
  EXPECT_TRUE(carried.empty());
  run.run_frame(live.graph(), 13);
  EXPECT_EQ(ctx.validation_counts().errors, 0u);
}

// The peak resident memory of this process, in bytes.
std::uint64_t peak_rss() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024;  // kilobytes on Linux
}

// A watched graph is looked at (stat) before it is read, and read within the loader's limit: a
// 600 MiB file is refused without being read (before, each poll read it whole, the process
// growing by more than a gigabyte, and only then found it too large); a graph replaced by a
// directory says so (before: "the file is empty"). Each is reported once, the last good graph
// renders on, and a good file again is swapped in.
TEST(HotReload, AWatchedGraphIsLookedAtBeforeItIsReadAndReadWithinTheLimit) {
  RoomOnDevice setup("static");
  auto& [ctx, reg, lib, d, rt, opts] = setup;
  const std::string path = ::testing::TempDir() + "hot_reload_bounded.yaml";
  std::filesystem::remove_all(path);
  write(path, taa_graph("bounded", 0.0));
  fg::reload::LiveGraph live(ctx, path, reg, lib, opts, d);
  ASSERT_TRUE(live.ok()) << d.format();
  fg::vk::Runner run(ctx);
  run.run_frame(live.graph(), 0);

  std::filesystem::resize_file(path, std::uint64_t{600} << 20);  // sparse: no disk used
  const std::uint64_t before = peak_rss();
  fg::Diagnostics big;
  EXPECT_EQ(live.poll(big), fg::reload::LiveGraph::Result::failed);
  EXPECT_NE(big.format().find(path + ": error: the pipeline file is larger than the limit of 8388608 bytes"),
            std::string::npos)
      << big.format();
  EXPECT_LT(peak_rss() - before, std::uint64_t{64} << 20) << "the file was read";
  fg::Diagnostics again;
  EXPECT_EQ(live.poll(again), fg::reload::LiveGraph::Result::unchanged) << again.format();
  EXPECT_FALSE(again.has_errors()) << "reported once";
  run.run_frame(live.graph(), 1);

  std::filesystem::remove(path);
  std::filesystem::create_directory(path);
  fg::Diagnostics dir;
  EXPECT_EQ(live.poll(dir), fg::reload::LiveGraph::Result::failed);
  EXPECT_NE(dir.format().find(path + ": error: cannot read: it is a directory, not a regular file"), std::string::npos)
      << dir.format();
  EXPECT_EQ(dir.format().find("empty"), std::string::npos) << dir.format();
  EXPECT_EQ(live.poll(dir), fg::reload::LiveGraph::Result::unchanged);
  run.run_frame(live.graph(), 2);
  // A live graph made from a directory says so as well.
  fg::Diagnostics made;
  fg::reload::LiveGraph from_dir(ctx, path, reg, lib, opts, made);
  EXPECT_FALSE(from_dir.ok());
  EXPECT_NE(made.format().find("it is a directory, not a regular file"), std::string::npos) << made.format();

  std::filesystem::remove(path);
  write(path, taa_graph("bounded again", 1.0));
  ASSERT_EQ(live.poll(d), fg::reload::LiveGraph::Result::reloaded) << d.format();
  run.run_frame(live.graph(), 3);
  EXPECT_EQ(ctx.validation_counts().errors, 0u);
}

// An edited shader: compiled again and the graph rebuilt with it, history carried; a shader that
// does not compile is reported at its file:line and the last good build keeps rendering. The
// shaders are edited in a copy of shaders/, never in the source tree.
TEST(HotReload, EditedShadersAreCompiledAgainAndABrokenOneKeepsTheLastGoodBuild) {
  RoomOnDevice setup("static");
  auto& [ctx, reg, lib, d, rt, opts] = setup;
  const std::string dir = ::testing::TempDir() + "hot_reload_shaders";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(std::string(FG_SOURCE_DIR) + "/shaders", dir, std::filesystem::copy_options::recursive);
  const std::string path = ::testing::TempDir() + "hot_reload_shader_graph.yaml";
  write(path, taa_graph("shaders", 0.0));
  fg::reload::LiveGraph live(ctx, path, reg, lib, opts, d);
  ASSERT_TRUE(live.ok()) << d.format();
  fg::reload::ShaderWatcher::Options so;
  so.to = dir;
  live.watch_shaders(so);
  fg::vk::Runner run(ctx);
  for (std::uint64_t f = 0; f < 3; ++f) run.run_frame(live.graph(), f);
  const double before = mean_byte(*live.graph().read("ldr", 2));
  EXPECT_EQ(live.poll(d), fg::reload::LiveGraph::Result::unchanged);

  const std::string shader = dir + "/tonemap/tonemap.comp";
  std::string src;
  {
    std::ifstream in(shader);
    src.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  const std::string store = "imageStore(dst, p, vec4(linear_to_srgb(c), 1.0));";
  ASSERT_NE(src.find(store), std::string::npos);
  auto edit = [&](const std::string& replacement) {
    std::string s = src;
    s.replace(s.find(store), store.size(), replacement);
    write(shader, s);
    // A new modification time even on a coarse clock.
    std::filesystem::last_write_time(shader, std::filesystem::last_write_time(shader) + std::chrono::seconds(1));
  };
  // Darker by a factor the shader applies before the sRGB curve.
  edit("imageStore(dst, p, vec4(linear_to_srgb(c * 0.25), 1.0));");
  std::vector<std::string> carried;
  ASSERT_EQ(live.poll(d, &carried), fg::reload::LiveGraph::Result::reloaded) << d.format();
  EXPECT_EQ(carried, std::vector<std::string>{"taa_out"});
  run.run_frame(live.graph(), 3);
  const double darker = mean_byte(*live.graph().read("ldr", 3));
  EXPECT_LT(darker, before * 0.8) << before << " -> " << darker;

  // Broken: reported at the shader's line, and the darker build keeps rendering.
  edit("imageStore(dst, p, vec4(linear_to_srgb(c * 0.25), 1.0)) this is not glsl;");
  fg::Diagnostics bad;
  EXPECT_EQ(live.poll(bad), fg::reload::LiveGraph::Result::failed);
  EXPECT_NE(bad.format().find(shader + ":"), std::string::npos) << bad.format();
  run.run_frame(live.graph(), 4);
  EXPECT_NEAR(mean_byte(*live.graph().read("ldr", 4)), darker, 2.0);

  // Fixed back to the original: as bright as before.
  edit(store);
  ASSERT_EQ(live.poll(d), fg::reload::LiveGraph::Result::reloaded) << d.format();
  run.run_frame(live.graph(), 5);
  EXPECT_NEAR(mean_byte(*live.graph().read("ldr", 5)), before, 2.0);
  EXPECT_EQ(ctx.validation_counts().errors, 0u);
  fg::vk::clear_shader_overrides();  // later tests in this process get the built-in shaders
}

// The command line: `fg run --watch` picks up an edit of the graph and of a shader, reports a
// broken shader and a broken graph while the last good build keeps rendering, picks up each fix,
// and on Ctrl-C writes its last frame; validation on throughout. The shaders are a copy.
TEST(HotReload, FgRunWatchFollowsEditsWhileFramesKeepComing) {
  const std::string dir = ::testing::TempDir() + "fg_watch";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy(std::string(FG_SOURCE_DIR) + "/shaders", dir + "/shaders",
                        std::filesystem::copy_options::recursive);
  const std::string graph = dir + "/graph.yaml", log = dir + "/log", shader = dir + "/shaders/tonemap/tonemap.comp";
  write(graph, taa_graph("watched", 0.0));
  // The steps, with the paths as shell variables. wait_for TEXT COUNT: until the log holds TEXT
  // COUNT times (60 s at most). put SECONDS FILE: FILE.new, dated SECONDS ahead, renamed over FILE,
  // so that the watcher sees the edit and its new time as one change: an edit and a touch after
  // it can be polled in between and reported twice, and a report counted twice let a later step
  // go on too early. A step that fails exits the script, and the trap then stops the program,
  // which would otherwise render its 100 000 frames on.
  const std::string script = "log='" + log + "'; graph='" + graph + "'; shader='" + shader + "'; dir='" + dir +
                             "'; fg='" + FG_BINARY_DIR + "/fg'\n" + R"sh(trap 'kill $pid 2>/dev/null' EXIT
wait_for() {
  for i in $(seq 1200); do
    [ "$(grep -c "$1" "$log")" -ge "$2" ] && return 0
    kill -0 $pid 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
put() { touch -d "+$1 seconds" "$2.new" && mv "$2.new" "$2"; }
"$fg" run "$graph" --watch --shader-source "$dir/shaders" --frames 100000 --size 64x36 --validate \
  --out "$dir/out" > "$log" 2>&1 &
pid=$!
wait_for watching 1 || exit 91
sed -i 's/exposure: 0.000000/exposure: 1.000000/' "$graph"
wait_for 'reloaded' 1 || exit 92
sed 's/linear_to_srgb(c), 1.0)/linear_to_srgb(c * 0.5), 1.0)/' "$shader" > "$shader.new"; put 2 "$shader"
wait_for 'reloaded' 2 || exit 93
{ cat "$shader"; echo 'this is not glsl'; } > "$shader.new"; put 4 "$shader"
wait_for 'keeping the last good graph' 1 || exit 94
sed '$d' "$shader" > "$shader.new"; put 6 "$shader"
wait_for 'reloaded' 3 || exit 95
echo 'passes: [ broken' >> "$graph"
wait_for 'keeping the last good graph' 2 || exit 96
sed -i '$d' "$graph"
wait_for 'reloaded' 4 || exit 97
kill -INT $pid
wait $pid
)sh";
  const std::string script_path = dir + "/run.sh";
  write(script_path, script);
  const int status = std::system(("bash " + script_path).c_str());
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_NE(text.find("history carried: taa_out"), std::string::npos) << text;
  EXPECT_NE(text.find(shader + ":"), std::string::npos) << "the broken shader's error names its file:\n" << text;
  EXPECT_NE(text.find(graph + ":"), std::string::npos) << "the broken graph's error names its file:\n" << text;
  std::ifstream rep(dir + "/out/report.json");
  const std::string report((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("\"reloads\": 4"), std::string::npos) << report;
  EXPECT_NE(report.find("\"errors\": 0"), std::string::npos) << report;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/ldr.png"));
}

// `--shader-source` names the folder a watched build reads its shaders from: one that is not
// there, or holds no copy of the shaders, is refused naming it before anything renders (before,
// it was taken, and no shader edit was ever seen).
TEST(HotReload, FgRunRefusesAShaderSourceThatIsNoCopyOfTheShaders) {
  const std::string dir = ::testing::TempDir() + "fg_watch_source";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/empty");
  const std::string graph = dir + "/graph.yaml", log = dir + "/log";
  write(graph, taa_graph("source", 0.0));
  struct Case {
    std::string folder, message;
  };
  for (const Case& c :
       {Case{dir + "/missing", "--shader-source: there is no such folder"},
        Case{graph, "--shader-source: it is not a folder"}, Case{dir + "/empty", "--shader-source: it holds no "}}) {
    SCOPED_TRACE(c.folder);
    const int status = std::system((std::string(FG_BINARY_DIR) + "/fg run " + graph + " --watch --shader-source " +
                                    c.folder + " --frames 3 --size 64x36 --out " + dir + "/out > " + log + " 2>&1")
                                       .c_str());
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_TRUE(WIFEXITED(status)) << text;
    EXPECT_EQ(WEXITSTATUS(status), 1) << text;
    EXPECT_NE(text.find(c.folder + ": error: " + c.message), std::string::npos) << text;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/ldr.png")) << "nothing rendered";
  }
}

}  // namespace hot_reload_test
}  // namespace
