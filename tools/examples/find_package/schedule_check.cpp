// A schedule test as a user writes one against the installed core: declare a graph, compile it
// on the CPU, and check what the compiler decided. Exit status 0 when every check holds.
#include <cstdio>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/plan.hpp"

int main() {
  fg::GraphBuilder b({1280, 720});
  b.texture("gbuffer", fg::Format::rgba16f);
  b.texture("lit", fg::Format::rgba16f);
  b.texture("debug", fg::Format::rgba8);
  b.texture("bloom", fg::Format::rgba16f);
  b.texture("ldr", fg::Format::rgba8);
  b.pass("gbuffer").write("gbuffer");
  b.pass("lighting").read("gbuffer").write("lit");
  b.pass("debug_view").read("gbuffer").write("debug");  // nothing reads it: culled
  b.pass("bloom").read("lit").write("bloom");
  b.pass("tonemap").read("bloom").write("ldr");
  b.output("ldr");
  fg::Diagnostics diags;
  const fg::CompiledGraph plan = fg::compile(std::move(b).build(), {}, diags);
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    failures += ok ? 0 : 1;
  };
  check(!diags.has_errors(), "the graph compiles");
  check(plan.is_culled("debug_view"), "an unread pass is culled");
  check(plan.position_of("gbuffer") < plan.position_of("lighting") &&
            plan.position_of("lighting") < plan.position_of("tonemap"),
        "passes run after what they read");
  // The G-buffer is dead once lighting has read it: bloom may take its memory.
  check(plan.memory.aliased_bytes < plan.memory.unaliased_bytes, "transients whose lifetimes do not overlap alias");
  check(!plan.barriers_before("lighting").empty(), "lighting waits for the G-buffer's write");
  if (diags.has_errors()) std::fputs(diags.format().c_str(), stderr);
  return failures == 0 ? 0 : 1;
}
