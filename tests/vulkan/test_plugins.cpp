// Pass plugins through the C ABI (framegraph/plugin/fg_plugin.h): the example plugin's type is
// registered like a built-in, swaps in by YAML, and renders what a CPU model of its curve gives;
// every broken plugin (missing file or symbol, ABI mismatch either way, malformed schema, taken
// name, failing create) is a clear error naming the file, never a crash; a graph's own
// `plugins:` list loads only with --allow-plugins. A plugin is a path, never a name searched for;
// its file is checked before dlopen (truncated, a FIFO, another machine's); its strings reach the
// terminal and JSON escaped, and counts over their limits refuse it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/text.hpp"
#include "framegraph/registry/roles.hpp"
#include "framegraph/io/image.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "passes/builtin.hpp"

namespace {
namespace plugins_test {

const std::string kFg = std::string(FG_BINARY_DIR) + "/fg";
const std::string kPlugins = std::string(FG_BINARY_DIR) + "/plugins/";
const std::string kExample = kPlugins + "fg_example_tonemap_reinhard.so";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `fg ARGS` run by the shell after `prefix` (a `cd DIR &&`, variables to set); its exit code, or
// -1 when it died of a signal.
int run_fg_after(const std::string& prefix, const std::string& args, std::string* out) {
  const std::string log =
      ::testing::TempDir() + "fg_plugin_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  const int status = std::system((prefix + " " + kFg + " " + args + " > " + log + " 2>&1").c_str());
  *out = read_text(log);
  if (!WIFEXITED(status)) return -1;
  const int rc = WEXITSTATUS(status);
  return rc > 128 ? -1 : rc;  // the shell's 128 + signal
}

int run_fg(const std::string& args, std::string* out) { return run_fg_after("", args, out); }

// gbuffer (no jitter) -> lighting -> a tone mapper of `type` with `params`, writing ldr.
std::string write_graph(const std::string& name, const std::string& type, const std::string& params,
                        const std::string& extra = "") {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream f(path);
  f << "framegraph: 1\n" << extra
    << "resources:\n  depth: { format: d32f }\n  normal: { format: rgba16f }\n  albedo: { format: rgba8 }\n"
       "  hdr: { format: rgba16f }\n  ldr: { format: rgba8 }\npasses:\n"
       "  - { name: gbuffer, type: scene.gbuffer, params: { jitter: false },\n"
       "      outputs: { depth: depth, normal: normal, albedo: albedo } }\n"
       "  - { name: lighting, type: scene.lighting, inputs: { depth: depth, normal: normal, albedo: albedo },\n"
       "      outputs: { color: hdr } }\n"
       "  - name: tonemap\n    type: "
    << type << "\n    params: { " << params
    << " }\n    inputs: { color: hdr }\n    outputs: { color: ldr }\noutputs: [ ldr ]\n";
  return path;
}

TEST(Plugins, TheExampleRegistersLikeABuiltinAndCanReplaceTonemap) {
  fg::Registry reg = fg::passes::builtin_registry();
  fg::vk::PluginHost host;
  fg::Diagnostics d;
  ASSERT_TRUE(host.load(kExample, reg, d)) << d.format();
  const fg::PassType* t = reg.find("example.tonemap_reinhard");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->family, "tonemap");
  EXPECT_TRUE(fg::schema_problems(*t).empty());
  EXPECT_EQ(host.source_of("example.tonemap_reinhard"), kExample);
  ASSERT_EQ(t->params.size(), 3u);
  EXPECT_EQ(t->params[2].choices, (std::vector<std::string>{"per_channel", "luminance"}));
  EXPECT_EQ(*t->params[1].max, 64.0);
  // It declares its role through fg_plugin_roles, as a built-in type does in its schema.
  EXPECT_EQ(t->roles.display, "color");
  EXPECT_EQ(fg::role_names(t->roles), (std::vector<std::string>{"display (color)"}));
  // Checked for replaceability the way built-ins are: each can stand in for the other.
  const fg::PassType* builtin = reg.find("tonemap");
  EXPECT_TRUE(fg::replacement_problems(*builtin, *t).empty());
  EXPECT_TRUE(fg::replacement_problems(*t, *builtin).empty());
  // Its implementation joins a pass library.
  fg::vk::PassLibrary lib(reg);
  host.add_to(lib);
  EXPECT_NE(lib.find("example.tonemap_reinhard"), nullptr);
}

// The CPU model of the plugin's curve, from the same HDR input.
float reinhard(float c, float white) { return c * (1.0f + c / (white * white)) / (1.0f + c); }

TEST(Plugins, SwappedInByYamlItRendersWhatItsCpuModelGives) {
  for (const std::string curve : {"per_channel", "luminance"}) {
    SCOPED_TRACE(curve);
    const double exposure = 0.5, white = 3.0;
    const std::string graph = write_graph("plugin_swap_" + curve, "example.tonemap_reinhard",
                                          "exposure: 0.5, white: 3.0, curve: " + curve);
    const std::string out = ::testing::TempDir() + "plugin_swap_out_" + curve;
    std::filesystem::remove_all(out);
    std::string log;
    ASSERT_EQ(run_fg("run " + graph + " --plugin " + kExample + " --size 96x54 --validate --dump hdr --out " + out, &log),
              0)
        << log;
    fg::Diagnostics d;
    auto hdr = fg::io::read_image(out + "/hdr.exr", d);
    auto ldr = fg::io::read_image(out + "/ldr.png", d);
    ASSERT_TRUE(hdr && ldr) << d.format();
    ASSERT_EQ(hdr->width, ldr->width);
    const float scale = static_cast<float>(std::pow(2.0, exposure));
    double worst = 0;
    std::size_t lit = 0;
    for (std::size_t i = 0; i < std::size_t{hdr->width} * hdr->height; ++i) {
      float c[3];
      for (int k = 0; k < 3; ++k) c[k] = std::max(0.0f, hdr->pixels[i * hdr->channels + k]) * scale;
      if (curve == "luminance") {
        const float y = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
        const float s = y > 0 ? reinhard(y, static_cast<float>(white)) / y : 0.0f;
        for (float& x : c) x *= s;
      } else {
        for (float& x : c) x = reinhard(x, static_cast<float>(white));
      }
      for (int k = 0; k < 3; ++k) {
        const double expect = fg::io::srgb_encode(std::clamp(static_cast<double>(c[k]), 0.0, 1.0));
        const double got = ldr->pixels[i * ldr->channels + k];  // PNG read back as [0, 1]
        worst = std::max(worst, std::abs(expect - got));
        lit += expect > 0.05;
      }
    }
    EXPECT_GT(lit, std::size_t{1000}) << "the frame is not black";
    EXPECT_LE(worst, 1.5 / 255.0) << "the 8-bit output is the curve within rounding";

    // And it is not the built-in operator.
    const std::string builtin = write_graph("plugin_swap_builtin", "tonemap", "exposure: 0.5");
    const std::string out2 = ::testing::TempDir() + "plugin_swap_builtin_out";
    ASSERT_EQ(run_fg("run " + builtin + " --size 96x54 --out " + out2, &log), 0) << log;
    auto other = fg::io::read_image(out2 + "/ldr.png", d);
    ASSERT_TRUE(other);
    double diff = 0;
    for (std::size_t i = 0; i < other->pixels.size(); ++i) diff = std::max(diff, static_cast<double>(std::abs(other->pixels[i] - ldr->pixels[i])));
    EXPECT_GT(diff, 10.0 / 255.0);
  }
}

TEST(Plugins, BrokenPluginsAreClearErrorsNamingTheFile) {
  const std::string graph = write_graph("plugin_broken", "example.tonemap_reinhard", "");
  struct Case {
    std::string plugin, message;
  };
  const std::vector<Case> cases = {
      {kPlugins + "no_such_plugin.so", "cannot load the plugin"},
      {kPlugins + "fg_test_plugin_no_entry.so", "has no 'fg_plugin_entry' entry point"},
      {kPlugins + "fg_test_plugin_newer_abi.so", "built for plugin ABI version 2, the host offers 1"},
      {kPlugins + "fg_test_plugin_older_abi.so", "built for plugin ABI version 0, and this host speaks version 1"},
      {kPlugins + "fg_test_plugin_malformed.so", "unknown format 'rgba16ff'"},
      {kPlugins + "fg_test_plugin_taken_name.so", "type name 'tonemap' is taken (by a built-in type)"},
      {kPlugins + "fg_test_plugin_bad_role.so", "role display names output 'colour', which the type does not declare"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.plugin);
    for (const std::string& cmd : {"run " + graph + " --size 64x36 --out " + ::testing::TempDir() + "plugin_broken_out",
                                   std::string("passes"), "validate " + graph}) {
      std::string log;
      EXPECT_EQ(run_fg(cmd + " --plugin " + c.plugin, &log), 1) << log;
      EXPECT_NE(log.find(c.plugin + ": error:"), std::string::npos) << "the error names the file:\n" << log;
      EXPECT_NE(log.find(c.message), std::string::npos) << log;
    }
  }
  // Loaded twice, under two names: the type is taken by the first.
  const std::string copy = ::testing::TempDir() + "fg_example_copy.so";
  std::filesystem::copy_file(kExample, copy, std::filesystem::copy_options::overwrite_existing);
  std::string log;
  EXPECT_EQ(run_fg("passes --plugin " + kExample + " --plugin " + copy, &log), 1) << log;
  EXPECT_NE(log.find("'example.tonemap_reinhard' is taken (by " + kExample + ")"), std::string::npos) << log;
  // A create that fails: an error at the pass, naming the plugin and its reason.
  EXPECT_EQ(run_fg("run " + graph + " --size 64x36 --out " + ::testing::TempDir() + "plugin_broken_out --plugin " +
                       kPlugins + "fg_test_plugin_create_fails.so",
                   &log),
            1)
      << log;
  EXPECT_NE(log.find(graph + ":"), std::string::npos) << log;
  EXPECT_NE(log.find("could not be created: this build of the plugin refuses every pass"), std::string::npos) << log;
  EXPECT_NE(log.find("fg_test_plugin_create_fails.so"), std::string::npos) << log;
  // fg validate creates every pass as fg run does, so it reports the same; --cpu-only does not.
  const std::string broken = " --plugin " + kPlugins + "fg_test_plugin_create_fails.so";
  EXPECT_EQ(run_fg("validate " + graph + broken, &log), 1) << log;
  EXPECT_NE(log.find("could not be created: this build of the plugin refuses every pass"), std::string::npos) << log;
  EXPECT_EQ(run_fg("validate " + graph + " --cpu-only" + broken, &log), 0) << log;
  EXPECT_NE(log.find("implementations not created (--cpu-only)"), std::string::npos) << log;
}

TEST(Plugins, AGraphsOwnPluginListLoadsOnlyWhenAllowed) {
  const std::string graph = write_graph("plugin_listed", "example.tonemap_reinhard", "white: 2.0",
                                        "plugins: [ " + kExample + " ]\n");
  const std::string out = ::testing::TempDir() + "plugin_listed_out";
  std::filesystem::remove_all(out);
  std::string log;
  EXPECT_EQ(run_fg("run " + graph + " --size 64x36 --out " + out, &log), 1) << log;
  EXPECT_NE(log.find(graph + ":2:"), std::string::npos) << "file:line:column of the list:\n" << log;
  EXPECT_NE(log.find("--allow-plugins"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(out + "/ldr.png")) << "nothing ran";
  EXPECT_EQ(run_fg("run " + graph + " --size 64x36 --validate --allow-plugins --out " + out, &log), 0) << log;
  EXPECT_TRUE(std::filesystem::exists(out + "/ldr.png"));
  // Named on the command line as well: loaded once.
  EXPECT_EQ(run_fg("run " + graph + " --size 64x36 --allow-plugins --plugin " + kExample + " --out " + out, &log), 0)
      << log;
  // A relative path is the graph file's folder's.
  const std::string dir = ::testing::TempDir() + "plugin_relative";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kExample, dir + "/tm.so", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(write_graph("plugin_relative_graph", "example.tonemap_reinhard", "", "plugins: [ tm.so ]\n"),
                             dir + "/graph.yaml", std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(run_fg("validate " + dir + "/graph.yaml --allow-plugins", &log), 0) << log;
  // The list's shape is checked like the rest of the file.
  const std::string bad = write_graph("plugin_bad_list", "tonemap", "", "plugins: { a: b }\n");
  EXPECT_EQ(run_fg("validate " + bad, &log), 1) << log;
  EXPECT_NE(log.find("plugins must be a list"), std::string::npos) << log;
}

// A fresh folder under the test's temporary directory.
std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A graph's `plugins:` entry is a path from the graph's folder, handed to dlopen with a slash:
// never a name dlopen searches LD_LIBRARY_PATH and the system's folders for. Before, `./tm.so` of
// a graph in the working directory became `tm.so`: the one beside it was not found, one in
// LD_LIBRARY_PATH ran its constructor, and `libz.so.1` loaded the system's libz.
TEST(Plugins, AGraphsPluginPathIsFromItsFolderNeverASearch) {
  const std::string dir = fresh_dir("plugin_beside"), elsewhere = fresh_dir("plugin_elsewhere");
  std::filesystem::copy_file(kExample, dir + "/tm.so");
  // Under the same name in LD_LIBRARY_PATH: a library whose constructor leaves a mark.
  std::filesystem::copy_file(kPlugins + "fg_test_plugin_marker.so", elsewhere + "/tm.so");
  const std::string mark = elsewhere + "/mark";
  const std::string search = "cd " + dir + " && FG_TEST_MARK=" + mark + " LD_LIBRARY_PATH=" + elsewhere;
  for (const std::string entry : {"./tm.so", "tm.so"}) {
    SCOPED_TRACE(entry);
    std::filesystem::copy_file(
        write_graph("plugin_beside_graph", "example.tonemap_reinhard", "", "plugins: [ " + entry + " ]\n"),
        dir + "/graph.yaml", std::filesystem::copy_options::overwrite_existing);
    std::string log;
    // From the graph's own folder, by a relative path: the plugin beside it.
    EXPECT_EQ(run_fg_after("cd " + dir + " &&", "validate graph.yaml --allow-plugins --cpu-only", &log), 0) << log;
    // With LD_LIBRARY_PATH naming a folder with a library of the same name: still the one beside it.
    std::filesystem::remove(mark);
    EXPECT_EQ(run_fg_after(search, "validate graph.yaml --allow-plugins --cpu-only", &log), 0) << log;
    EXPECT_FALSE(std::filesystem::exists(mark)) << "the library in LD_LIBRARY_PATH ran its code:\n" << log;
    EXPECT_EQ(run_fg_after(search, "validate " + dir + "/graph.yaml --allow-plugins --cpu-only", &log), 0) << log;
    EXPECT_FALSE(std::filesystem::exists(mark)) << log;
  }
  // A name found nowhere beside the graph is not looked for elsewhere: not the system's libz.
  std::filesystem::copy_file(
      write_graph("plugin_libz_graph", "example.tonemap_reinhard", "", "plugins: [ libz.so.1 ]\n"), dir + "/z.yaml");
  std::string log;
  EXPECT_EQ(run_fg_after("cd " + dir + " &&", "validate z.yaml --allow-plugins --cpu-only", &log), 1) << log;
  EXPECT_NE(log.find("z.yaml:2:"), std::string::npos) << "the entry's line:\n" << log;
  EXPECT_NE(log.find("plugin 'libz.so.1' is not found beside the graph: there is no " + dir + "/libz.so.1"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("entry point"), std::string::npos) << "a library was loaded:\n" << log;
}

// `--plugin NAME` is the file ./NAME, never a search either; `--plugin ''` (which dlopen takes
// for the program itself) is a usage error.
TEST(Plugins, APluginOnTheCommandLineIsAPathNeverASearch) {
  const std::string dir = fresh_dir("plugin_cli"), elsewhere = fresh_dir("plugin_cli_elsewhere");
  std::filesystem::copy_file(kExample, dir + "/tm.so");
  std::filesystem::copy_file(kPlugins + "fg_test_plugin_marker.so", elsewhere + "/tm.so");
  const std::string mark = elsewhere + "/mark";
  std::string log;
  EXPECT_EQ(run_fg_after("cd " + dir + " && FG_TEST_MARK=" + mark + " LD_LIBRARY_PATH=" + elsewhere,
                         "passes example.tonemap_reinhard --plugin tm.so", &log),
            0)
      << log;
  EXPECT_NE(log.find("Extended Reinhard"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(mark)) << "the library in LD_LIBRARY_PATH ran its code:\n" << log;
  EXPECT_EQ(run_fg_after("cd " + dir + " &&", "passes --plugin libz.so.1", &log), 1) << log;
  EXPECT_NE(log.find("libz.so.1: error: cannot load the plugin: file not found"), std::string::npos) << log;
  EXPECT_EQ(run_fg("passes --plugin ''", &log), 2) << log;
  EXPECT_NE(log.find("an empty path names no plugin"), std::string::npos) << log;
  const std::string graph = write_graph("plugin_cli_empty", "tonemap", "");
  EXPECT_EQ(run_fg("validate " + graph + " --cpu-only --plugin ''", &log), 2) << log;
}

// A plugin file is checked before dlopen maps it. Before, a truncated copy died of SIGBUS printing
// nothing, a FIFO blocked forever, and another machine's library was "No such file or directory".
TEST(Plugins, APluginFileIsCheckedBeforeDlopenSeesIt) {
  const std::string dir = fresh_dir("plugin_files");
  const std::string elf = read_text(kExample);
  ASSERT_GT(elf.size(), 9000u);
  ASSERT_EQ(elf.substr(0, 4),
            "\x7f"
            "ELF");
  auto put = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
    return dir + "/" + name;
  };
  auto patched = [&](std::size_t offset, unsigned char value) {
    std::string b = elf;
    b[offset] = static_cast<char>(value);
    return b;
  };
  const unsigned char machine = static_cast<unsigned char>(elf[18]);  // e_machine, little-endian
  const unsigned char other = machine == 62 ? 183 : 62;               // AArch64 on x86-64, else x86-64
  ASSERT_EQ(mkfifo((dir + "/fifo.so").c_str(), 0600), 0);
  std::filesystem::create_directories(dir + "/folder.so");
  struct Case {
    std::string plugin, message;
  };
  const std::vector<Case> cases = {
      {put("cut2000.so", elf.substr(0, 2000)), "it is truncated: program header"},
      {put("cut9000.so", elf.substr(0, 9000)), "it is truncated: program header"},
      {put("cut40.so", elf.substr(0, 40)), "it is 40 bytes, too short for an ELF header"},
      {dir + "/fifo.so", "it is a FIFO (named pipe), not a regular file"},
      {dir + "/folder.so", "it is a directory, not a regular file"},
      {put("text.so", std::string(200, 'x')), "it is not an ELF file"},
      {put("machine.so", patched(18, other)), "it is built for " + std::string(other == 183 ? "AArch64" : "x86-64")},
      {put("exec.so", patched(16, 2)), "it is an executable, not a shared object"},             // e_type ET_EXEC
      {put("class.so", patched(4, 1)), "it is a 32-bit ELF file, and this program is 64-bit"},  // EI_CLASS
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.plugin);
    std::string log;
    // `timeout`: a FIFO that blocked the open would otherwise hang the suite.
    EXPECT_EQ(run_fg_after("timeout 60", "passes --plugin " + c.plugin, &log), 1) << log;
    EXPECT_NE(log.find(c.plugin + ": error: cannot load the plugin: " + c.message), std::string::npos) << log;
  }
  // The untouched copy loads: the checks refuse only what is wrong.
  std::string log;
  EXPECT_EQ(run_fg("passes example.tonemap_reinhard --plugin " + put("whole.so", elf), &log), 0) << log;
}

// Whether `s` would reach a terminal as it is: valid UTF-8 with no control character but the
// line breaks between lines.
bool terminal_safe(const std::string& s) {
  if (!fg::valid_utf8(s)) return false;
  for (unsigned char c : s)
    if ((c < 0x20 && c != '\n') || c == 0x7f) return false;
  return true;
}

// A plugin's docs with ANSI escapes, a bell, a line break and bytes that are not UTF-8 reach the
// terminal and JSON escaped (before, raw: colours, a retitled terminal, a forged "error:" line);
// a name holding them refuses the plugin, quoted safely.
TEST(Plugins, APluginsStringsReachTheTerminalAndJsonEscaped) {
  const std::string plugin = kPlugins + "fg_test_plugin_hostile_1.so";
  std::string log;
  ASSERT_EQ(run_fg("passes test.hostile --plugin " + plugin, &log), 0) << log;
  EXPECT_TRUE(terminal_safe(log)) << log;
  EXPECT_NE(log.find("Red \\x1B[31mALERT\\x1B[0m, a bell \\x07, and bytes \\xFF\\xFE that are not UTF-8"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("line one fg: error: a line the plugin forged"), std::string::npos) << "one line:\n" << log;
  EXPECT_NE(log.find("\\x1B]0;pwned\\x07 sets the terminal's title"), std::string::npos) << log;

  ASSERT_EQ(run_fg("passes test.hostile --json --plugin " + plugin, &log), 0) << log;
  const auto j = nlohmann::json::parse(log);
  ASSERT_EQ(j.size(), 1u);
  for (const std::string& doc : {j[0]["doc"].get<std::string>(), j[0]["inputs"][0]["doc"].get<std::string>(),
                                 j[0]["params"][0]["doc"].get<std::string>()}) {
    SCOPED_TRACE(doc);
    EXPECT_TRUE(terminal_safe(doc)) << "the string JSON holds is safe too, not only its encoding";
  }
  EXPECT_EQ(j[0]["doc"], "Red \\x1B[31mALERT\\x1B[0m, a bell \\x07, and bytes \\xFF\\xFE that are not UTF-8");

  const std::string named = kPlugins + "fg_test_plugin_hostile_2.so";
  EXPECT_EQ(run_fg("passes --plugin " + named, &log), 1) << log;
  EXPECT_TRUE(terminal_safe(log)) << log;
  EXPECT_NE(log.find(named + ": error: the plugin's schema is malformed: type 'test.hostile': the slot name "
                             "'col\\x1B[2Jor' holds control characters or bytes that are not UTF-8"),
            std::string::npos)
      << log;
}

// An enum's sweep_count over the 64 a quality knob may is refused, naming the param, without
// reading the sweep array (of 2) past its end; before, 64 values were read from it.
TEST(Plugins, ASweepLongerThanAKnobMayIsRefusedNamingTheParam) {
  const std::string plugin = kPlugins + "fg_test_plugin_hostile_3.so";
  std::string log;
  EXPECT_EQ(run_fg("passes --plugin " + plugin, &log), 1) << log;
  EXPECT_NE(log.find(plugin + ": error: the plugin's schema is malformed: type 'test.hostile', param 'mode' declares "
                              "100 sweep values, more than the 64 a quality knob may"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("sweep index"), std::string::npos) << "nothing read past the array:\n" << log;
}

// A plugin declares a lens by naming the float params that hold it (FgPassRoles::lens_*): the
// host reads it from a pass's params as the lens reference does for a built-in DoF.
TEST(Plugins, APluginDeclaresItsLensByTheParamsThatHoldIt) {
  fg::Registry reg = fg::passes::builtin_registry();
  fg::vk::PluginHost host;
  fg::Diagnostics d;
  ASSERT_TRUE(host.load(kPlugins + "fg_test_plugin_lens_1.so", reg, d)) << d.format();
  const fg::PassType* t = reg.find("test.lens_blur");
  ASSERT_NE(t, nullptr);
  ASSERT_TRUE(t->roles.lens);
  EXPECT_EQ(fg::role_names(t->roles), (std::vector<std::string>{"estimator (color -> out)", "lens"}));
  fg::GraphBuilder b({64, 36});
  b.texture("hdr", fg::Format::rgba16f);
  b.texture("depth", fg::Format::d32f);
  b.texture("blurred", fg::Format::rgba16f);
  b.pass("blur", "test.lens_blur")
      .param("focus_m", {7.25, {}})
      .param("aperture", {1.4, {}})
      .read("hdr", fg::Access::sampled, "color")
      .read("depth", fg::Access::sampled, "depth")
      .write("blurred", fg::Access::storage_write, "out");
  b.output("blurred");
  const fg::GraphDesc g = std::move(b).build();
  const auto lens = fg::graph_lens(fg::graph_roles(g, reg), d);
  ASSERT_TRUE(lens) << d.format();
  EXPECT_DOUBLE_EQ(lens->focus_m, 7.25);
  EXPECT_DOUBLE_EQ(lens->f_number, 1.4);
  EXPECT_DOUBLE_EQ(lens->focal_m, 0.035);   // the param's default, in millimetres
  EXPECT_DOUBLE_EQ(lens->max_coc_px, 24.0);  // likewise
  EXPECT_DOUBLE_EQ(lens->sensor_m, fg::scene::ThinLens{}.sensor_m);  // not named: the default lens's

  for (const auto& [variant, expected] :
       {std::pair<const char*, const char*>{"2", "role lens: lens_f_number names 'rings', which is not a float param"},
        {"3", "role lens: it needs both lens_focus_distance and lens_f_number"}}) {
    fg::Registry r2 = fg::passes::builtin_registry();
    fg::vk::PluginHost h2;
    fg::Diagnostics bad;
    const std::string path = kPlugins + "fg_test_plugin_lens_" + variant + ".so";
    EXPECT_FALSE(h2.load(path, r2, bad)) << variant;
    EXPECT_NE(bad.format().find(expected), std::string::npos) << bad.format();
    EXPECT_NE(bad.format().find(path), std::string::npos) << bad.format();
    EXPECT_EQ(r2.find("test.lens_blur"), nullptr) << "a refused plugin registers nothing";
  }
}

}  // namespace plugins_test
}  // namespace
