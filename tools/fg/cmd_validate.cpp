// `fg validate`: every check short of recording a frame. The graph and its plan first, as `fg
// plan` makes them; then every pass's implementation is created on the device as `fg run`
// creates it, so a mistake in a pass's C++ (a slot its type lacks, a binding list out of its
// shader's order, a push-constant block the pass does not fill) is reported here, at the pass,
// and not by the first run.
#include <iostream>

#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {
namespace {

// Imports are the engine's images, of which validation has none: they become the graph's own
// resources (kept after the frame, as the engine's are, so what writes them stays live), and
// the passes that use them are created like the rest.
GraphDesc without_imports(GraphDesc g) {
  for (auto& r : g.resources)
    if (r.imported) r.imported = false, r.exported = true;
  return g;
}

// Creates every scheduled pass's implementation; what goes wrong goes to `diags`. Returns what
// was checked, for the summary line.
std::string create_implementations(const ValidateArgs& args, const GraphDesc& graph, const CompileOptions& opts,
                                   Diagnostics& diags) {
  scene::Runtime rt;  // scene passes read the scene: the default one stands in
  bool usage = false;
  if (!load_runtime("room", "", {}, "", rt, diags, usage)) return {};
  try {
    vk::ContextOptions vo;
    vo.device = args.device;
    vk::Context ctx(vo);
    const auto lib = pass_library(args.plugins);
    vk::GpuGraphOptions go;
    go.compile = opts;
    go.runtime = &rt;
    go.allow_bypass = args.allow_bypass;
    vk::GpuGraph gpu(ctx, without_imports(graph), lib, go, diags);
    if (!gpu.ok()) return {};
    return "every implementation created on " + ctx.device_name() +
           (gpu.bypassed().empty() ? std::string() : ", " + std::to_string(gpu.bypassed().size()) + " bypassed");
  } catch (const vk::Error& e) {
    if (!args.device.empty()) {
      diags.error({}, std::string("cannot open device '") + args.device + "': " + e.what(), "");
      return {};
    }
    diags.warning({}, std::string("no Vulkan device to create the pass implementations on (") + e.what() + ")",
                  "the graph and its plan were checked; the implementations were not");
    return "implementations not created: no device";
  } catch (const vk::RegistrationError& e) {
    diags.error({}, std::string("the pass library is built wrongly: ") + e.what(), "");
    return {};
  }
}

}  // namespace

int run_validate(const ValidateArgs& args, const Registry& reg) {
  CompileOptions opts;
  if (!args.size.empty()) {
    Extent2D e;
    if (!size_option(args.size, e, "1280x720")) return kExitUsage;
    opts.output_size = e;
  }
  Diagnostics diags;
  std::optional<GraphDesc> graph;
  const CompiledGraph plan = load_and_compile(args.graph, reg, opts, diags, &graph);
  std::string created = "implementations not created (--cpu-only)";
  std::size_t abstract = 0;
  if (graph)
    for (const auto& p : graph->passes) abstract += p.type.empty();
  if (abstract > 0)
    created = std::to_string(abstract) + " abstract pass(es): a schedule to plan, with nothing to create";
  else if (!diags.has_errors() && graph && !args.cpu_only)
    created = create_implementations(args, *graph, opts, diags);
  std::cerr << diags.format();
  if (diags.has_errors()) {
    std::cerr << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  std::cout << args.graph << ": ok (" << plan.order.size() << " of " << plan.graph.passes.size() << " passes live, "
            << plan.lifetimes.phys.size() << " resources; " << created << ")\n";
  return kExitOk;
}

}  // namespace fg::cli
