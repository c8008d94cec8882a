// `fg cost`: what each pass of a graph would cost on GPUs that are not here. One frame of the
// graph runs on the device at hand (lavapipe here) with the counting variants of its shaders, so
// its dispatches, bytes and loop trips are the scene's; each program is then compiled by each
// GPU's own compiler (RADV without the hardware) and costed by the model (framegraph/cost).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "framegraph/core/read.hpp"
#include "framegraph/cost/gpu_model.hpp"
#include "framegraph/cost/model.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/cost.hpp"
#include "framegraph/vk/plugin_host.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {
namespace {

std::string num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::isfinite(v) ? v : 0.0);
  return buf;
}

// Columns padded to their widest cell, the first `left` of them left-aligned.
std::string table(const std::vector<std::vector<std::string>>& rows, std::size_t left) {
  std::vector<std::size_t> width;
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  std::ostringstream o;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string pad(width[i] - r[i].size(), ' ');
      line += (i ? "  " : "") + (i < left ? r[i] + pad : pad + r[i]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    o << "  " << line << "\n";
  }
  return o.str();
}

std::string loops_text(const cost::StageWork& s) {
  std::string t;
  for (const auto& l : s.loops) {
    if (!t.empty()) t += ' ';
    t += std::to_string(l.id) + ":";
    t += l.measured() ? num(l.trips, 1) + "/" + num(l.assumed, 1) : "?/" + num(l.assumed, 1);
  }
  return t.empty() ? "-" : t;
}

nlohmann::ordered_json stats_json(const cost::ShaderStats& s) {
  return {{"stage", s.stage},
          {"wave_size", s.wave_size},
          {"vgprs", s.vgprs},
          {"sgprs", s.sgprs},
          {"spilled_vgprs", s.spilled_vgprs},
          {"spilled_sgprs", s.spilled_sgprs},
          {"lds_bytes", s.lds_bytes},
          {"scratch_bytes", s.scratch_bytes},
          {"code_bytes", s.code_bytes},
          {"instructions", s.instructions},
          {"waves_per_simd", s.waves_per_simd},
          {"latency_cycles", s.latency},
          {"inverse_throughput_cycles", s.inv_throughput},
          {"loops_left", s.loops_left}};
}

nlohmann::ordered_json frame_json(const vk::FrameCost& f, const cost::GpuModel& gpu) {
  nlohmann::ordered_json j;
  j["gpu"] = {{"id", gpu.id},
              {"product", gpu.product},
              {"architecture", gpu.architecture},
              {"compute_units", gpu.compute_units},
              {"simds", gpu.simds()},
              {"clock_mhz", gpu.clock_mhz},
              {"bandwidth_gb_s", gpu.bandwidth_gbs},
              {"rops", gpu.rops},
              {"source", gpu.source},
              {"compiler", f.device}};
  j["copy_ms"] = f.copy_ms;
  j["frame_ms"] = f.ms;
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const auto& p : f.passes) {
    nlohmann::ordered_json pj;
    pj["pass"] = p.name;
    pj["type"] = p.type;
    pj["modelled"] = p.modelled;
    if (!p.note.empty()) pj["note"] = p.note;
    pj["ms"] = p.ms;
    pj["copy_ratio"] = p.copy_ratio;
    pj["alu_ms"] = p.alu_ms;
    pj["memory_ms"] = p.memory_ms;
    pj["export_ms"] = p.export_ms;
    pj["waves"] = p.waves;
    pj["bytes_read"] = p.bytes_read;
    pj["bytes_written"] = p.bytes_written;
    nlohmann::ordered_json ds = nlohmann::ordered_json::array();
    for (const auto& d : p.dispatches) {
      nlohmann::ordered_json dj;
      dj["shader"] = d.shader;
      dj["groups"] = {d.groups[0], d.groups[1], d.groups[2]};
      nlohmann::ordered_json stages = nlohmann::ordered_json::array();
      for (const auto& s : d.work.stages) {
        auto sj = stats_json(s.stats);
        sj["invocations"] = s.invocations;
        const auto scaled = cost::scale_loops(s);
        sj["modelled_latency_cycles"] = scaled.latency;
        sj["modelled_cycles_per_wave"] = scaled.inv_throughput;
        nlohmann::ordered_json loops = nlohmann::ordered_json::array();
        for (const auto& l : s.loops)
          loops.push_back(
              {{"loop", l.id},
               {"parent", l.parent},
               {"trips_per_wave", l.measured() ? nlohmann::ordered_json(l.trips) : nlohmann::ordered_json()},
               {"assumed_per_wave", l.assumed},
               {"own_latency_cycles", l.own_latency},
               {"own_throughput_cycles", l.own_throughput}});
        sj["loops"] = loops;
        stages.push_back(sj);
      }
      dj["stages"] = stages;
      dj["bytes_read"] = d.work.bytes_read;
      dj["bytes_written"] = d.work.bytes_written;
      dj["waves"] = d.model.waves;
      dj["alu_ms"] = d.model.alu_ms;
      dj["memory_ms"] = d.model.memory_ms;
      dj["export_ms"] = d.model.export_ms;
      dj["ms"] = d.model.ms;
      dj["bound"] = d.model.bound;
      ds.push_back(dj);
    }
    pj["dispatches"] = ds;
    passes.push_back(pj);
  }
  j["passes"] = passes;
  j["notes"] = f.notes;
  return j;
}

std::string frame_text(const vk::FrameCost& f, const cost::GpuModel& gpu) {
  std::ostringstream o;
  o << gpu.product << " (" << gpu.id << ", " << gpu.architecture << "): " << gpu.compute_units << " CUs, "
    << gpu.simds() << " SIMDs at " << num(gpu.clock_mhz, 0) << " MHz, " << num(gpu.bandwidth_gbs, 1) << " GB/s, "
    << gpu.rops << " ROPs (" << gpu.source << "); compiled by " << f.device << "\n";
  o << "  frame " << num(f.ms, 4) << " ms; copy of one rgba16f image of " << f.size.width << "x" << f.size.height
    << " (util/copy.comp) " << num(f.copy_ms, 4) << " ms\n\n";
  std::vector<std::vector<std::string>> rows{
      {"pass", "type", "ms", "x copy", "alu ms", "memory ms", "waves", "MB read", "MB written", "bound"}};
  for (const auto& p : f.passes) {
    std::string bound = "-";
    double top = 0;
    for (const auto& d : p.dispatches)
      if (d.model.ms > top) top = d.model.ms, bound = d.model.bound;
    if (!p.modelled) {
      rows.push_back({p.name, p.type, "-", "-", "-", "-", "-", "-", "-", "not modelled"});
      continue;
    }
    rows.push_back({p.name, p.type, num(p.ms, 4), num(p.copy_ratio, 2), num(p.alu_ms, 4), num(p.memory_ms, 4),
                    num(p.waves, 0), num(p.bytes_read / 1e6, 2), num(p.bytes_written / 1e6, 2), bound});
  }
  rows.push_back({"frame", "", num(f.ms, 4), num(f.copy_ms > 0 ? f.ms / f.copy_ms : 0, 2), "", "", "", "", "", ""});
  o << table(rows, 2) << "\n";
  std::vector<std::vector<std::string>> drows{{"pass", "shader", "stage", "groups", "VGPRs", "SGPRs", "spills", "LDS",
                                               "scratch", "waves/SIMD", "instr", "latency", "cycles/wave",
                                               "loops trips/assumed", "ms", "bound"}};
  for (const auto& p : f.passes)
    for (const auto& d : p.dispatches)
      for (std::size_t s = 0; s < d.work.stages.size(); ++s) {
        const auto& st = d.work.stages[s];
        const auto scaled = cost::scale_loops(st);
        drows.push_back(
            {s == 0 ? p.name : "", s == 0 ? d.shader : "", st.stats.stage,
             d.groups[0]
                 ? std::to_string(d.groups[0]) + "x" + std::to_string(d.groups[1]) + "x" + std::to_string(d.groups[2])
                 : num(st.invocations, 0) + " inv",
             std::to_string(st.stats.vgprs), std::to_string(st.stats.sgprs),
             std::to_string(st.stats.spilled_vgprs + st.stats.spilled_sgprs), std::to_string(st.stats.lds_bytes),
             std::to_string(st.stats.scratch_bytes), std::to_string(st.stats.waves_per_simd),
             std::to_string(st.stats.instructions), num(scaled.latency, 0), num(scaled.inv_throughput, 0),
             loops_text(st), s == 0 ? num(d.model.ms, 4) : "", s == 0 ? d.model.bound : ""});
      }
  o << table(drows, 3);
  for (const auto& p : f.passes)
    if (!p.note.empty()) o << "  note: " << p.name << ": " << p.note << "\n";
  for (const auto& n : f.notes) o << "  note: " << n << "\n";
  return o.str();
}

// Each pass's measured GPU ms from an `fg bench` results.json (the first result's medians) or
// an `fg run` report.json (the median of each pass over its frames after the third), and where
// they came from. Empty with a message in `why` when the file is neither.
std::vector<std::pair<std::string, double>> read_measured(const std::string& path, std::string& from,
                                                          std::string& why) {
  // A bench results.json of the most measurements fg bench takes is a few megabytes.
  Diagnostics d;
  const auto text =
      read_bounded(path, {64u << 20, "measurements file", "give an fg bench results.json or an fg run report.json"}, d);
  if (!text) {
    const Diagnostic& e = d.items().front();
    why = path + ": " + e.message + (e.hint.empty() ? "" : "; " + e.hint);
    return {};
  }
  const auto j = nlohmann::json::parse(*text, nullptr, false);
  std::vector<std::pair<std::string, double>> out;
  if (j.is_discarded() || !j.is_object()) {
    why = path + " is not JSON";
    return {};
  }
  if (j.contains("results") && j["results"].is_array() && !j["results"].empty()) {
    const auto& r = j["results"][0];
    for (const auto& p : r.value("passes", nlohmann::json::array()))
      if (p.contains("pass") && p.contains("ms") && p["ms"].is_number())
        out.push_back({p["pass"].get<std::string>(), p["ms"].get<double>()});
    from = "fg bench, " + j.value("device", std::string("?")) + ", " + j.value("time", std::string("?")) + ", '" +
           r.value("combination", std::string("?")) + "' on " + r.value("camera", std::string("?"));
  } else if (j.contains("gpu_ms") && j["gpu_ms"].is_array()) {
    std::map<std::string, std::vector<double>> per;
    std::vector<std::string> order;
    const auto& frames = j["gpu_ms"];
    for (std::size_t f = frames.size() > 3 ? 3 : 0; f < frames.size(); ++f)
      for (const auto& [name, ms] : frames[f].items()) {
        if (!ms.is_number()) continue;
        if (!per.count(name)) order.push_back(name);
        per[name].push_back(ms.get<double>());
      }
    for (const auto& name : order) {
      auto v = per[name];
      std::sort(v.begin(), v.end());
      out.push_back({name, v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2])});
    }
    from = "fg run, " + j.value("device", std::string("?"));
  }
  if (out.empty()) why = path + " holds no per-pass times (an fg bench results.json or an fg run report.json)";
  return out;
}

// Ranks from 1, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

// Spearman's rank correlation: Pearson's correlation of the ranks. NaN below two values.
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || a.size() != b.size()) return NAN;
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size()), mean = (n + 1) / 2;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
}

// The GPUs --gpu names ("all": every one the model knows), each once; by default two. False,
// having said why, for a GPU the model does not know.
bool gpus_option(const std::vector<std::string>& ids, std::vector<const cost::GpuModel*>& gpus) {
  for (const auto& id : ids) {
    if (id == "all") {
      for (const auto& m : cost::gpu_models()) gpus.push_back(&m);
      continue;
    }
    const cost::GpuModel* m = cost::find_gpu_model(id);
    if (!m) {
      std::cerr << "fg: --gpu " << id << " is not a GPU the cost model knows (" << cost::gpu_model_ids() << ", all)\n";
      return false;
    }
    if (std::find(gpus.begin(), gpus.end(), m) == gpus.end()) gpus.push_back(m);
  }
  if (gpus.empty()) gpus = {cost::find_gpu_model("navi21"), cost::find_gpu_model("vega10")};
  return true;
}

// One frame of the graph as the counting shaders saw it, and what the frame was made of.
struct Capture {
  vk::CapturedFrame frame;
  Extent2D size;
  std::vector<SkippedPass> skipped;
};

// Runs `frames` frames of the graph with the counting shaders and reads the last one back. An
// exit code when the graph does not build or its counts do not fit.
std::optional<int> capture_frame(vk::Context& ctx, const GraphDesc& graph, const vk::PassLibrary& lib,
                                 const vk::GpuGraphOptions& go, const CostArgs& args, Diagnostics& diags,
                                 Capture& out) {
  vk::CostCapture capture(ctx, true);
  vk::GpuGraph gpu(ctx, graph, lib, go, diags);
  std::cerr << diags.format();
  if (!gpu.ok()) {
    std::cerr << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  out.size = gpu.plan().graph.output_size;
  out.skipped = gpu.skipped();
  vk::Runner run(ctx);
  int f = 0;
  for (; f < args.frames; ++f) run.run_frame(gpu, static_cast<std::uint64_t>(f));
  // A frame that counted more than the capture had room for is counted again, with more.
  bool read = capture.read_frame(out.frame);
  for (int again = 0; !read && again < 3; ++again, ++f) {
    run.run_frame(gpu, static_cast<std::uint64_t>(f));
    read = capture.read_frame(out.frame);
  }
  if (!read) {
    std::cerr << "fg: the loop counts did not fit in the room the capture could make\n";
    return kExitInvalid;
  }
  return std::nullopt;
}

// The measured times against each GPU's modelled ones, for the passes both have (in the
// measurement's order): a table in `text`, and `doc`'s "comparison".
void compare_measured(const std::vector<std::pair<std::string, double>>& measured, const std::string& measured_from,
                      const std::vector<const cost::GpuModel*>& gpus, const std::vector<vk::FrameCost>& costs,
                      nlohmann::ordered_json& doc, std::ostringstream& text) {
  std::vector<std::vector<std::string>> rows{{"pass", "measured ms", "rank"}};
  for (const auto* g : gpus) rows[0].insert(rows[0].end(), {g->id + " ms", "rank"});
  std::vector<double> m;
  std::vector<std::vector<double>> modelled(gpus.size());
  std::vector<std::string> names;
  for (const auto& entry : measured) {
    const std::string& name = entry.first;
    std::vector<double> per;
    for (const auto& fc : costs) {
      const auto it = std::find_if(fc.passes.begin(), fc.passes.end(),
                                   [&](const vk::PassCost& p) { return p.name == name && p.modelled; });
      if (it == fc.passes.end()) break;
      per.push_back(it->ms);
    }
    if (per.size() != gpus.size()) continue;
    names.push_back(name);
    m.push_back(entry.second);
    for (std::size_t g = 0; g < gpus.size(); ++g) modelled[g].push_back(per[g]);
  }
  const auto mr = ranks(m);
  std::vector<std::vector<double>> gr;
  for (const auto& v : modelled) gr.push_back(ranks(v));
  nlohmann::ordered_json cmp, passes_j = nlohmann::ordered_json::array(), rho_j;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<std::string> r{names[i], num(m[i], 4), num(mr[i], 1)};
    nlohmann::ordered_json pj{{"pass", names[i]}, {"measured_ms", m[i]}};
    for (std::size_t g = 0; g < gpus.size(); ++g) {
      r.push_back(num(modelled[g][i], 4));
      r.push_back(num(gr[g][i], 1));
      pj[gpus[g]->id + "_ms"] = modelled[g][i];
    }
    rows.push_back(r);
    passes_j.push_back(pj);
  }
  text << "measured (" << measured_from << ") against modelled:\n"
       << table(rows, 1) << "  Spearman's rank correlation:";
  for (std::size_t g = 0; g < gpus.size(); ++g) {
    const double rho = spearman(m, modelled[g]);
    rho_j[gpus[g]->id] = std::isfinite(rho) ? nlohmann::ordered_json(rho) : nlohmann::ordered_json();
    text << " " << gpus[g]->id << " " << num(rho, 3);
  }
  text << " (" << names.size() << " passes)\n";
  cmp["measured_from"] = measured_from;
  cmp["passes"] = passes_j;
  cmp["spearman"] = rho_j;
  doc["comparison"] = cmp;
}

}  // namespace

int run_cost(const CostArgs& args, const Registry& reg) {
  std::vector<const cost::GpuModel*> gpus;
  if (!gpus_option(args.gpus, gpus)) return kExitUsage;
  CompileOptions copts;
  if (!args.size.empty()) {
    Extent2D e;
    if (!size_option(args.size, e, "1920x1080")) return kExitUsage;
    copts.output_size = e;
  }
  if (args.frames < 1 || args.frames > 1000) {
    std::cerr << "fg: --frames takes 1..1000 (got " << args.frames << ")\n";
    return kExitUsage;
  }
  std::vector<std::pair<std::string, double>> measured;
  std::string measured_from;
  if (!args.measured.empty()) {
    std::string why;
    measured = read_measured(args.measured, measured_from, why);
    if (measured.empty()) {
      std::cerr << "fg: --measured: " << why << "\n";
      return kExitInvalid;
    }
  }
  Diagnostics diags;
  auto graph = yaml::load_graph_file(args.graph, reg, diags);
  if (!graph) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  bool usage = false;
  for (const auto& s : args.sets) apply_set(s, *graph, reg, diags, usage);
  if (!args.sets.empty()) resolve_slot_layers(*graph, reg, diags, true);
  scene::Runtime rt;
  load_runtime(args.scene, "", args.scene_options, args.camera, rt, diags, usage);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return usage ? kExitUsage : kExitInvalid;
  }
  try {
    vk::ContextOptions vo;
    vo.validation = args.validate;
    vo.device = args.device;
    vk::Context ctx(vo);
    const auto lib = pass_library(args.plugins);
    vk::GpuGraphOptions go;
    go.compile = copts;
    go.runtime = &rt;
    if (!args.no_skip) go.scene_facts = SceneFacts{scene::smoothest_roughness(rt.scene)};
    Capture captured;
    if (const auto rc = capture_frame(ctx, *graph, lib, go, args, diags, captured)) return *rc;
    const vk::CapturedFrame& frame = captured.frame;
    const Extent2D size = captured.size;
    if (const auto v = ctx.validation_counts().errors; v > 0) {
      std::cerr << "fg: " << v << " validation error(s)\n";
      return kExitInvalid;
    }
    nlohmann::ordered_json doc;
    std::ostringstream text;
    const std::string camera = rt.path.name;
    doc["graph"] = args.graph;
    doc["size"] = {size.width, size.height};
    doc["scene"] = args.scene;
    doc["camera"] = camera;
    doc["frame"] = frame.frame;
    doc["counted_on"] = ctx.device_name();
    doc["model"] = cost::model_statement();
    nlohmann::ordered_json skip = nlohmann::ordered_json::array();
    for (const auto& s : captured.skipped) skip.push_back({{"pass", s.pass}, {"reason", s.reason}});
    doc["skipped"] = skip;
    text << "fg cost: " << args.graph << " at " << size.width << "x" << size.height << ", scene " << args.scene
         << ", camera " << camera << ", frame " << frame.frame << "; loop trips counted on " << ctx.device_name()
         << "\n";
    for (const auto& s : captured.skipped) text << "skipped: " << s.pass << " (" << s.reason << ")\n";
    text << "model: " << cost::model_statement() << "\n\n";
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    std::vector<vk::FrameCost> costs;
    for (const cost::GpuModel* gpu : gpus) {
      vk::CostModeller modeller(*gpu);
      costs.push_back(modeller.model(frame, size));
      models.push_back(frame_json(costs.back(), *gpu));
      text << frame_text(costs.back(), *gpu) << "\n";
    }
    doc["gpus"] = models;
    if (!measured.empty()) compare_measured(measured, measured_from, gpus, costs, doc, text);
    if (args.json)
      std::cout << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    else
      std::cout << text.str();
    return kExitOk;
  } catch (const vk::Error& e) {
    std::cerr << "fg: " << e.what() << "\n";
    return kExitInvalid;
  }
}

}  // namespace fg::cli
