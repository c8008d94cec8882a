#include "framegraph/vk/cost.hpp"

#include <algorithm>
#include <cmath>

#include "fg_vk_shaders.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/shader_variants.hpp"

namespace fg::vk {
namespace {

std::uint64_t hash_words(std::span<const std::uint32_t> w, std::uint64_t h = 1469598103934665603ull) {
  for (std::uint32_t x : w) h = (h ^ x) * 1099511628211ull;
  return h ^ w.size();
}

std::string compute_key(const ComputeRecipe& r) {
  std::string k = std::to_string(hash_words(r.spirv)) + ":" + std::to_string(hash_words(r.spec)) + ":" +
                  std::to_string(r.push_bytes) + ":";
  for (int x : r.kinds) k += std::to_string(x) + ",";
  return k;
}

constexpr std::uint32_t kMinusOne = 0xffffffffu;

}  // namespace

CostModeller::CostModeller(const cost::GpuModel& gpu) : gpu_(gpu), device_(gpu) {}

double CostModeller::probe_latency() {
  if (probe_ >= 0) return probe_;
  const auto words = shaders::util::cost_probe_comp();
  const auto without = device_.compute(words, {}, true, 0, {{kSpecCount, 0}, {kSpecProbe, kMinusOne}});
  const auto with = device_.compute(words, {}, true, 0, {{kSpecCount, 0}, {kSpecProbe, 0}});
  probe_ = std::max(0.0, with.latency - without.latency);
  return probe_;
}

const CostModeller::Compiled& CostModeller::compile(const CapturedProgram& p) {
  const std::string key = compute_key(p.compute);
  if (const auto it = compiled_.find(key); it != compiled_.end()) return it->second;
  const ComputeRecipe& r = p.compute;
  NullDevice::Spec spec;
  for (std::uint32_t i = 0; i < r.spec.size(); ++i) spec.push_back({i, r.spec[i]});
  auto with = [&](std::initializer_list<std::pair<std::uint32_t, std::uint32_t>> extra) {
    NullDevice::Spec s = spec;
    s.insert(s.end(), extra.begin(), extra.end());
    return s;
  };
  Compiled c;
  c.stats = device_.compute(r.spirv, r.kinds, false, r.push_bytes, spec);
  const auto& marks = p.info.loops;
  if (!marks.empty()) {
    // What each loop adds: the shader with the loop (and what it holds) compiled out.
    std::vector<double> dl, dt;
    for (const auto& m : marks) {
      const auto off = device_.compute(r.spirv, r.kinds, false, r.push_bytes, with({{m.spec_id, 0}}));
      dl.push_back(std::max(0.0, c.stats.latency - off.latency));
      dt.push_back(std::max(0.0, c.stats.inv_throughput - off.inv_throughput));
    }
    // How many executions of each body the estimate assumed: the probe in the body against the
    // probe outside any loop.
    const auto counting = counting_variant(r.spirv);
    const double unit = counting.empty() ? 0.0 : probe_latency();
    cost::ShaderStats base;
    if (unit > 0)
      base = device_.compute(counting, r.kinds, true, r.push_bytes, with({{kSpecCount, 0}, {kSpecProbe, kMinusOne}}));
    for (std::size_t i = 0; i < marks.size(); ++i) {
      cost::LoopWeight w;
      w.id = marks[i].id;
      w.parent = marks[i].parent;
      w.own_latency = dl[i];
      w.own_throughput = dt[i];
      for (std::size_t j = 0; j < marks.size(); ++j)
        if (marks[j].parent == marks[i].id) w.own_latency -= dl[j], w.own_throughput -= dt[j];
      w.own_latency = std::max(0.0, w.own_latency);
      w.own_throughput = std::max(0.0, w.own_throughput);
      if (unit > 0) {
        const auto probed =
            device_.compute(counting, r.kinds, true, r.push_bytes,
                            with({{kSpecCount, 0}, {kSpecProbe, static_cast<std::uint32_t>(marks[i].id)}}));
        w.assumed = std::max(0.0, probed.latency - base.latency) / unit;
      }
      c.loops.push_back(w);
    }
    if (unit <= 0) c.note = "no counting variant: its loops are weighed as the compiler assumed";
  }
  return compiled_[key] = std::move(c);
}

FrameCost CostModeller::model(const CapturedFrame& frame, Extent2D size) {
  FrameCost out;
  out.gpu = gpu_.id;
  out.device = device_.device_name();
  out.size = size;
  // The copy: the backend's copy shader over one rgba16f image of the output's size.
  if (copy_ms_ < 0 || !(copy_size_ == size)) {
    const auto stats = device_.compute(
        shaders::util::copy_comp(),
        {static_cast<int>(ComputeBinding::Kind::sampled), static_cast<int>(ComputeBinding::Kind::storage_image)}, false,
        0, {});
    cost::Work w;
    w.what = "util/copy.comp";
    const double px = static_cast<double>(size.width) * size.height;
    const double groups = std::ceil(size.width / 8.0) * std::ceil(size.height / 8.0);
    w.stages.push_back({stats, {}, groups * 64, groups * std::ceil(64.0 / std::max(1u, stats.wave_size))});
    w.bytes_read = w.bytes_written = px * texel_bytes(Format::rgba16f);
    copy_ms_ = cost::model_work(w, gpu_).ms;
    copy_size_ = size;
  }
  out.copy_ms = copy_ms_;
  bool unmarked = false;
  for (const auto& cp : frame.passes) {
    PassCost pc;
    pc.name = cp.name;
    pc.type = cp.type;
    for (const auto& d : cp.dispatches) {
      const CapturedProgram& prog = frame.programs[static_cast<std::size_t>(d.program)];
      const Compiled& c = compile(prog);
      DispatchCost dc;
      dc.shader = prog.shader.empty() ? "(a program built outside the project)" : prog.shader;
      std::copy(std::begin(d.groups), std::end(d.groups), dc.groups);
      const double local =
          static_cast<double>(prog.info.local_size[0]) * prog.info.local_size[1] * prog.info.local_size[2];
      const double groups = static_cast<double>(d.groups[0]) * d.groups[1] * d.groups[2];
      cost::StageWork st{c.stats, c.loops, groups * local, groups * std::ceil(local / std::max(1u, c.stats.wave_size))};
      const auto& trips = c.stats.wave_size <= 32 ? d.trips32 : d.trips64;
      for (std::size_t k = 0; k < st.loops.size() && k < trips.size(); ++k) st.loops[k].trips = trips[k];
      if (c.stats.loops_left > static_cast<int>(c.loops.size())) unmarked = true;
      dc.work.what = dc.shader;
      dc.work.stages.push_back(std::move(st));
      dc.work.bytes_read = static_cast<double>(d.bytes_read);
      dc.work.bytes_written = static_cast<double>(d.bytes_written);
      dc.model = cost::model_work(dc.work, gpu_);
      if (!c.note.empty() && pc.note.empty()) pc.note = dc.shader + ": " + c.note;
      pc.dispatches.push_back(std::move(dc));
    }
    for (std::size_t g = 0; g < cp.graphics_programs.size(); ++g) {
      const CapturedProgram& prog = frame.programs[static_cast<std::size_t>(cp.graphics_programs[g])];
      std::string gkey = "g";
      for (const auto& stage : prog.draw.stages) gkey += ":" + std::to_string(hash_words(stage));
      auto& stats = drawn_[gkey];
      if (stats.empty()) stats = device_.graphics(prog.draw);
      DispatchCost dc;
      dc.shader = prog.shader;
      dc.work.what = prog.shader;
      // The pass's invocations go to its first graphics program (the built-in passes bind one).
      const bool counted = cp.statistics && g == 0;
      for (const auto& s : stats) {
        const double n = !counted                ? 0.0
                         : s.stage == "vertex"   ? static_cast<double>(cp.vertex_invocations)
                         : s.stage == "fragment" ? static_cast<double>(cp.fragment_invocations)
                                                 : 0.0;
        dc.work.stages.push_back({s, {}, n, 0});
      }
      if (g == 0) {
        dc.work.bytes_read = static_cast<double>(cp.bytes_read);
        dc.work.bytes_written = static_cast<double>(cp.bytes_written);
        dc.work.pixels_exported = counted ? static_cast<double>(cp.fragment_invocations) * cp.color_targets : 0.0;
      }
      if (!cp.statistics) pc.note = "no pipeline statistics on this device: its draws' invocations are not counted";
      dc.model = cost::model_work(dc.work, gpu_);
      pc.dispatches.push_back(std::move(dc));
    }
    pc.modelled = !pc.dispatches.empty();
    if (!pc.modelled)
      pc.note = "not modelled: it ran no program the cost model can see (a plugin's own pipelines, or a bypass)";
    for (const auto& d : pc.dispatches) {
      pc.waves += d.model.waves;
      pc.bytes_read += d.work.bytes_read;
      pc.bytes_written += d.work.bytes_written;
      pc.alu_ms += d.model.alu_ms;
      pc.memory_ms += d.model.memory_ms;
      pc.export_ms += d.model.export_ms;
      pc.ms += d.model.ms;
    }
    pc.copy_ratio = out.copy_ms > 0 ? pc.ms / out.copy_ms : 0.0;
    out.ms += pc.ms;
    out.passes.push_back(std::move(pc));
  }
  if (!frame.counted) out.notes.push_back("loop trips were not counted: loops are weighed as the compiler assumed");
  if (unmarked)
    out.notes.push_back(
        "a shader keeps loops that are not marked (shaders/common/cost.glsl): they are weighed as the "
        "compiler assumed");
  return out;
}

}  // namespace fg::vk
