// A schedule test as a user writes one against the installed core: declare a graph, compile it
// on the CPU, and check what the compiler decided with the assertions of
// framegraph/core/expect.hpp, whose messages name the graph's passes and resources. It needs no
// test framework; with GoogleTest each check is `EXPECT_TRUE(r) << r;`. Exit status 0 when every
// check holds.
#include <cstdio>
#include <iostream>

#include "framegraph/core/builder.hpp"
#include "framegraph/core/expect.hpp"
#include "framegraph/core/plan.hpp"

int main() {
  fg::GraphBuilder b({1280, 720});
  b.texture("gbuffer", fg::Format::rgba16f);
  b.texture("lit", fg::Format::rgba16f);
  b.texture("debug", fg::Format::rgba8);
  b.texture("bloom", fg::Format::rgba16f);
  b.texture("taa", fg::Format::rgba16f).history();
  b.texture("ldr", fg::Format::rgba8);
  b.pass("gbuffer").write("gbuffer");
  b.pass("lighting").read("gbuffer").write("lit");
  b.pass("debug_view").read("gbuffer").write("debug");  // nothing reads it: culled
  b.pass("bloom").read("lit").write("bloom");
  b.pass("temporal").read("bloom").read_prev("taa").write("taa");
  b.pass("tonemap").read("taa").write("ldr");
  b.output("ldr");
  fg::Diagnostics diags;
  const fg::CompiledGraph plan = fg::compile(std::move(b).build(), {}, diags);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return 1;
  }
  namespace expect = fg::expect;
  int failures = 0;
  auto check = [&](const expect::Result& r, const char* what) {
    std::cout << (r ? "ok   " : "FAIL ") << what << (r ? "" : ": ") << (r ? "" : r.message) << "\n";
    failures += r ? 0 : 1;
  };
  check(expect::culled(plan, "debug_view"), "an unread pass is culled");
  check(expect::runs_before(plan, "lighting", "bloom"), "passes run after what they read");
  check(expect::runs_before(plan, "temporal", "tonemap"), "the tonemap reads TAA's output");
  // The lit image is dead before TAA writes this frame's output: it borrows that memory (and the
  // G-buffer and bloom share theirs), so the frame takes no more than its peak: 24.75 MiB.
  check(expect::share_memory(plan, "lit", "taa"), "the lit image lives in TAA's memory until TAA writes it");
  check(expect::share_memory(plan, "gbuffer", "bloom"), "bloom reuses the G-buffer's memory");
  check(expect::never_share_memory(plan, "taa", "taa@prev"), "this frame's TAA output never overwrites last frame's");
  check(expect::two_copies(plan, "taa"), "last frame's TAA output is kept beside this frame's");
  check(expect::memory_at_most(plan, 40u << 20), "the frame fits in 40 MiB");
  return failures == 0 ? 0 : 1;
}
