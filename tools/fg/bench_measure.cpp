// The bench session's runs: a combination's graph built on the device and run frame after frame,
// timed by its timestamps (measured) or captured for the cost model (model), its output read back
// and scored against the ground truths, and crops of the last frame.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "framegraph/metrics/reflection_score.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/vk/cost.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "framegraph/vk/runner.hpp"
#include "tools/fg/bench_session.hpp"
#include "tools/fg/bench_stats.hpp"
#include "tools/fg/detail/bench_camera.hpp"

namespace fg::cli::bench {

// What a scored run read back.
struct Session::Run {
  std::vector<std::string> names, types;  // the scheduled passes
  std::vector<io::Image> tests;           // the output's last frames (the temporal window)
  std::optional<vk::Readback> reflection, depth, normal;
  std::vector<std::string> bypassed;
};

namespace {

// An image's channels as display values for the LDR metrics: rgba8 outputs are display values
// already; linear ones are display-encoded.
io::Image display(const io::Image& img, bool linear) { return linear ? metrics::display_encode(img) : img; }

// The mean of `map`'s channel 0 over the pixels `mask` keeps (all when empty).
double masked_mean(const io::Image& map, const std::vector<std::uint8_t>* mask) {
  double sum = 0;
  std::size_t n = 0;
  const std::size_t px = std::size_t{map.width} * map.height;
  for (std::size_t i = 0; i < px; ++i) {
    if (mask && !(*mask)[i]) continue;
    const double v = map.pixels[i * map.channels];
    if (!std::isfinite(v)) continue;
    sum += v;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : NAN;
}

double share(const std::vector<std::uint8_t>& mask) {
  std::size_t count = 0;
  for (auto v : mask) count += v != 0;
  return static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(mask.size(), 1));
}

io::Image8 crop8(const io::Image& img, int x0, int y0, int w, int h, bool linear) {
  const io::Image d = display(img, linear);
  io::Image8 out{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), 3,
                 std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) {
        const std::size_t src =
            (static_cast<std::size_t>(y0 + y) * d.width + static_cast<std::size_t>(x0 + x)) * d.channels +
            static_cast<std::size_t>(std::min<std::uint32_t>(static_cast<std::uint32_t>(k), d.channels - 1));
        const float v = d.pixels[src];
        out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 +
                   static_cast<std::size_t>(k)] =
            static_cast<std::uint8_t>(std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 255.0f));
      }
  return out;
}

io::Image8 crop_heat(const io::Image& map, int x0, int y0, int w, int h) {
  io::Image sub{static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), 1,
                std::vector<float>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      sub.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          map.pixels[(static_cast<std::size_t>(y0 + y) * map.width + static_cast<std::size_t>(x0 + x)) * map.channels];
  return metrics::heat_map(sub);
}

io::Image readback_image(const vk::Readback& r) {
  return r.format == Format::rgba8 ? truth::display_image(r) : truth::hdr_image(r);
}

// The reflection against the planar mirror over the present mask (psnr ... covered_flip) and
// over the whole floor (floor_*): as it is (a miss is black), and split into coverage and accuracy
// where it is confident (the premultiplied colour over its confidence).
Score mirror_score(const io::Image& truth, const io::Image& test, const std::vector<std::uint8_t>& present,
                   const std::vector<std::uint8_t>& floor) {
  const auto r = metrics::reflection_scores(truth, test, {present, floor}, kCoveredConfidence);
  Score s;
  s.ssim = s.temporal = NAN;
  s.pixel_share = r[0].pixel_share;
  s.psnr = r[0].psnr;
  s.flip = r[0].flip;
  s.coverage = r[0].coverage;
  s.covered_psnr = r[0].covered_psnr;
  s.covered_flip = r[0].covered_flip;
  s.floor_share = r[1].pixel_share;
  s.floor_psnr = r[1].psnr;
  s.floor_flip = r[1].flip;
  s.floor_coverage = r[1].coverage;
  s.floor_covered_psnr = r[1].covered_psnr;
  s.floor_covered_flip = r[1].covered_flip;
  return s;
}

}  // namespace

std::optional<Round> Session::run(const GraphDesc& g, Camera& cam, bool score, Run* out, Diagnostics& diags) {
  vk::GpuGraphOptions go;
  go.compile.output_size = size_;
  go.runtime = &cam.rt;
  go.serialize_for_timing = !model();
  go.scene_facts = SceneFacts{scene::smoothest_roughness(cam.rt.scene)};
  std::unique_ptr<vk::CostCapture> capture;
  if (model()) capture = std::make_unique<vk::CostCapture>(*ctx_, true);
  vk::GpuGraph gpu(*ctx_, g, *lib_, go, diags);
  if (!gpu.ok()) return std::nullopt;
  const auto& plan = gpu.plan();
  vk::Runner runner(*ctx_);
  const int frames = o_.frames, win = window(cam);
  const bool mirror = !reflection_.empty() && std::any_of(refs_.begin(), refs_.end(), [](const ReferenceSpec& r) {
    return r.kind == ReferenceSpec::Kind::mirror;
  });
  std::vector<std::vector<double>> per_pass(plan.order.size());
  for (int f = 0; f < frames; ++f) {
    if (stopped()) {
      diags.error({}, "interrupted", "");
      return std::nullopt;
    }
    runner.run_frame(gpu, static_cast<std::uint64_t>(f));
    if (!model() && f >= o_.warmup) {
      // A conditional pass counts on the frames it runs; a frame that skips it costs it nothing.
      const auto ms = gpu.pass_milliseconds();
      const auto& runs = gpu.last_frame_runs();
      for (std::size_t i = 0; i < ms.size() && i < per_pass.size(); ++i)
        per_pass[i].push_back(i < runs.size() && !runs[i].ran ? 0.0 : ms[i]);
    }
    if (!score) continue;
    if (f >= frames - win) {
      auto r = gpu.read(output_, static_cast<std::uint64_t>(f));
      if (!r) {
        diags.error({}, "cannot read back '" + output_ + "'", "");
        return std::nullopt;
      }
      out->tests.push_back(readback_image(*r));
    }
    if (f == frames - 1) {
      if (mirror) {
        out->reflection = gpu.read(reflection_, static_cast<std::uint64_t>(f));
        out->depth = gpu.read(depth_, static_cast<std::uint64_t>(f));
      }
      if (has_composite_ && !normal_.empty()) out->normal = gpu.read(normal_, static_cast<std::uint64_t>(f));
    }
  }
  if (out) {
    for (const int p : plan.order) {
      out->names.push_back(plan.graph.passes[static_cast<std::size_t>(p)].name);
      out->types.push_back(plan.graph.passes[static_cast<std::size_t>(p)].type);
    }
    out->bypassed = gpu.bypassed();
  }
  Round round;
  if (!model()) {
    for (const auto& v : per_pass) round.pass_ms.push_back(median_of(v));
    round.copy_ms = copy_ms_;
    return round;
  }
  // The model: the last frame's capture (one more frame when its counts did not fit).
  vk::CapturedFrame frame;
  bool read = capture->read_frame(frame);
  for (int again = 0; !read && again < 3; ++again) {
    runner.run_frame(gpu, static_cast<std::uint64_t>(frames + again));
    read = capture->read_frame(frame);
  }
  if (!read) {
    diags.error({}, "the cost model's loop counts did not fit", "");
    return std::nullopt;
  }
  const vk::FrameCost fc = modeller_->model(frame, size_);
  for (std::size_t i = 0; i < plan.order.size(); ++i) {
    const std::string name = plan.graph.passes[static_cast<std::size_t>(plan.order[i])].name;
    const auto it =
        std::find_if(fc.passes.begin(), fc.passes.end(), [&](const vk::PassCost& p) { return p.name == name; });
    round.pass_ms.push_back(it == fc.passes.end() ? 0.0 : it->ms);
  }
  round.copy_ms = copy_ms_ = fc.copy_ms;
  return round;
}

std::optional<Round> Session::time_round(const Combination& c, std::size_t camera, Diagnostics& diags) {
  auto g = graph_for(c, false, diags);
  if (!g) return std::nullopt;
  return run(*g, *cams_[camera], false, nullptr, diags);
}

std::optional<Measurement> Session::measure(const Combination& combo, std::size_t camera, const std::string& crop_stem,
                                            Diagnostics& diags) {
  auto g = graph_for(combo, true, diags);
  if (!g) return std::nullopt;
  Measurement m;
  m.camera = camera_names_[camera];
  m.time = time_name();
  {
    CompileOptions co;
    co.output_size = size_;
    Diagnostics scratch;
    m.memory_bytes = compile(*g, co, scratch).memory.aliased_bytes;
  }
  Camera& cam = *cams_[camera];
  Run out;
  auto round = run(*g, cam, true, &out, diags);
  if (!round) return std::nullopt;
  m.rounds.push_back(std::move(*round));
  for (std::size_t i = 0; i < out.names.size(); ++i) m.passes.push_back({out.names[i], out.types[i]});
  const int win = window(cam);
  const std::uint64_t last = static_cast<std::uint64_t>(o_.frames - 1);

  // Where the output is scored: away from the reflections the references lack.
  if (has_composite_ && !normal_.empty() && !cam.output_mask && out.normal && out.normal->format == Format::rgba16f) {
    const io::Image n = truth::hdr_image(*out.normal);
    std::vector<std::uint8_t> keep(std::size_t{n.width} * n.height);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const float* px = &n.pixels[i * 4];
      const bool surface = px[0] * px[0] + px[1] * px[1] + px[2] * px[2] > 0.0f;
      keep[i] = !surface || px[3] >= static_cast<float>(fade_end_);
    }
    cam.output_mask = std::move(keep);
  }
  const std::vector<std::uint8_t>* mask = cam.output_mask ? &*cam.output_mask : nullptr;
  const bool linear = output_format_ == Format::rgba16f;
  io::Image last_map;
  const io::Image* last_ref = nullptr;
  for (const auto& spec : refs_) {
    if (spec.kind == ReferenceSpec::Kind::mirror) {
      if (!out.reflection || !out.depth || out.reflection->format != Format::rgba16f ||
          out.depth->format != Format::d32f) {
        diags.error({}, "cannot read back '" + reflection_ + "' (rgba16f) and '" + depth_ + "' (d32f)", "");
        return std::nullopt;
      }
      std::vector<float> z(out.depth->bytes.size() / 4);
      std::memcpy(z.data(), out.depth->bytes.data(), out.depth->bytes.size());
      const auto* truth = mirror(camera, last, z, diags);
      if (!truth) return std::nullopt;
      Score s = mirror_score(truth->color, truth::hdr_image(*out.reflection), truth->present, truth->floor);
      s.reference = spec.name();
      s.resource = reflection_;
      m.scores.push_back(s);
      continue;
    }
    Score s;
    s.reference = spec.name();
    s.resource = output_;
    std::vector<io::Image> refs, scored;
    for (int k = 0; k < win; ++k) {
      const std::uint64_t f = last + 1 - static_cast<std::uint64_t>(win) + static_cast<std::uint64_t>(k);
      const io::Image* r = reference(spec, camera, f, diags);
      if (!r) return std::nullopt;
      const io::Image& test = out.tests[static_cast<std::size_t>(k)];
      if (r->width != test.width || r->height != test.height) {
        diags.error({}, "the reference and the output differ in size", "");
        return std::nullopt;
      }
      io::Image t = test;
      if (mask)  // pixels not scored take the reference's values
        for (std::size_t i = 0; i < mask->size(); ++i)
          if (!(*mask)[i])
            for (std::uint32_t ch = 0; ch < t.channels && ch < r->channels; ++ch)
              t.pixels[i * t.channels + ch] = r->pixels[i * r->channels + ch];
      refs.push_back(display(*r, linear));
      scored.push_back(display(t, linear));
      if (k == win - 1) {
        io::Image map;
        if (linear)
          metrics::hdr_flip(*r, t, 67.0, &map);
        else
          metrics::flip(*r, t, 67.0, &map);
        s.flip = masked_mean(map, mask);
        last_map = std::move(map);
        last_ref = r;
      }
    }
    // PSNR over the window's frames (their mean squared error; on a still camera the window is
    // the last frame): one frame's PSNR under motion hangs on where its jitter fell.
    if (mask) {
      s.pixel_share = share(*mask);
      s.psnr = metrics::psnr_over_masked(scored, refs, *mask);
    } else {
      s.psnr = metrics::psnr_over(scored, refs);
    }
    s.ssim = metrics::ssim(refs.back(), scored.back());
    s.temporal = cam.moving && win >= 2 ? metrics::temporal_error(scored, refs) : NAN;
    m.scores.push_back(s);
  }

  // Crops of the last frame: output, the first reference, the error map, from the same window.
  if (!crop_stem.empty() && !o_.crops_dir.empty() && last_ref) {
    if (cam.crop_x < 0) choose_crop(last_map, camera);
    std::error_code ec;
    std::filesystem::create_directories(o_.crops_dir, ec);
    Diagnostics scratch;
    const std::string outf = crop_stem + "_out.png", err = crop_stem + "_err.png";
    const std::string ref = "ref_" + std::to_string(camera) + ".png";
    io::write_png(o_.crops_dir + "/" + outf,
                  crop8(out.tests.back(), cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h, linear), scratch);
    io::write_png(o_.crops_dir + "/" + err, crop_heat(last_map, cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h),
                  scratch);
    if (!std::filesystem::exists(o_.crops_dir + "/" + ref, ec) || !cam.ref_crop_written)
      io::write_png(o_.crops_dir + "/" + ref, crop8(*last_ref, cam.crop_x, cam.crop_y, cam.crop_w, cam.crop_h, linear),
                    scratch);
    cam.ref_crop_written = true;
    if (!scratch.has_errors()) m.crops = {outf, ref, err};
  }
  for (const auto& b : out.bypassed) diags.warning({}, "pass '" + b + "' ran as a bypass", "");
  m.summarise();
  return m;
}

void Session::choose_crop(const io::Image& err, std::size_t camera) {
  Camera& c = *cams_[camera];
  c.crop_w = static_cast<int>(std::min<std::uint32_t>(size_.width, std::max<std::uint32_t>(64, size_.width / 3)));
  c.crop_h = static_cast<int>(std::min<std::uint32_t>(size_.height, std::max<std::uint32_t>(48, size_.height / 3)));
  // The window with the most error, on a grid of quarter-crop steps.
  double best = -1;
  const int sw = std::max(1, c.crop_w / 4), sh = std::max(1, c.crop_h / 4);
  for (int y = 0; y + c.crop_h <= static_cast<int>(err.height); y += sh)
    for (int x = 0; x + c.crop_w <= static_cast<int>(err.width); x += sw) {
      double sum = 0;
      for (int j = y; j < y + c.crop_h; j += 2)
        for (int i = x; i < x + c.crop_w; i += 2) {
          const double v =
              err.pixels[(static_cast<std::size_t>(j) * err.width + static_cast<std::size_t>(i)) * err.channels];
          if (std::isfinite(v)) sum += v;
        }
      if (sum > best) best = sum, c.crop_x = x, c.crop_y = y;
    }
  if (c.crop_x < 0) c.crop_x = c.crop_y = 0;
}

}  // namespace fg::cli::bench
