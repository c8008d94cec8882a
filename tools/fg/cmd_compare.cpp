// `fg compare A B`: image-quality numbers for a capture against a reference.
//
// FLIP comes in two kinds. LDR-FLIP compares display values (what a PNG stores); HDR-FLIP compares
// linear HDR values (what an EXR stores) over a range of exposures. `--flip auto` picks hdr when
// either file is an EXR (by its magic bytes: io::read_image reports the container) and ldr for two PNGs. Each
// input is brought to what the chosen kind takes: for hdr a PNG is sRGB-decoded to linear, for ldr
// an EXR is display-encoded (metrics::display_encode: Reinhard, then sRGB). PSNR and SSIM always
// see the values as read.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <optional>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {

namespace {

// JSON has no infinity: an identical pair's PSNR is written as null (text output says "inf").
nlohmann::ordered_json number_or_null(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

// sRGB-encoded values (a PNG's) to linear; alpha (channel 1 of 2, channel 3 of 4) is kept.
io::Image srgb_decode(io::Image image) {
  const std::size_t ch = image.channels;
  const std::size_t colour = ch == 2 || ch == 4 ? ch - 1 : ch;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (i % ch >= colour) continue;
    const float c = image.pixels[i];
    image.pixels[i] = static_cast<float>(io::srgb_decode(c));
  }
  return image;
}

}  // namespace

int run_compare(const CompareArgs& args) {
  if (!(args.ppd >= metrics::kMinPixelsPerDegree && args.ppd <= metrics::kMaxPixelsPerDegree)) {
    std::cerr << "fg: --ppd takes 1..250 pixels per degree (got " << args.ppd << ")\n";
    return kExitUsage;
  }
  Diagnostics diags;
  io::FileKind a_kind = io::FileKind::png, b_kind = io::FileKind::png;
  const std::optional<io::Image> a = io::read_image(args.a, diags, &a_kind);
  const std::optional<io::Image> b = io::read_image(args.b, diags, &b_kind);
  if (!a || !b || !metrics::comparable(*a, *b, diags, args.a, args.b)) {
    std::cerr << diags.format();
    std::cerr << "fg: cannot compare '" << args.a << "' and '" << args.b << "'\n";
    return kExitInvalid;
  }
  std::cerr << diags.format();  // warnings from the readers, if any

  const bool a_exr = a_kind == io::FileKind::exr, b_exr = b_kind == io::FileKind::exr;
  const bool hdr = args.flip == "hdr" || (args.flip == "auto" && (a_exr || b_exr));

  io::Image error_map;
  metrics::HdrFlipExposures exposures;
  const double psnr = metrics::psnr(*a, *b);
  const double ssim = metrics::ssim(*a, *b);
  double flip = 0.0;
  if (hdr) {
    flip =
        metrics::hdr_flip(a_exr ? *a : srgb_decode(*a), b_exr ? *b : srgb_decode(*b), args.ppd, &error_map, &exposures);
  } else {
    flip = metrics::flip(a_exr ? metrics::display_encode(*a) : *a, b_exr ? metrics::display_encode(*b) : *b, args.ppd,
                         &error_map);
  }
  const std::size_t bad_a = metrics::non_finite(*a);
  const std::size_t bad_b = metrics::non_finite(*b);

  if (!args.heatmap.empty()) {
    Diagnostics write_diags;
    if (!io::write_png(args.heatmap, metrics::heat_map(error_map), write_diags)) {
      std::cerr << write_diags.format() << "fg: cannot write the heat map '" << args.heatmap << "'\n";
      return kExitInvalid;
    }
  }

  if (args.json) {
    nlohmann::ordered_json out;
    out["psnr"] = number_or_null(psnr);
    out["ssim"] = number_or_null(ssim);
    out["flip"] = number_or_null(flip);
    out["flip_kind"] = hdr ? "hdr" : "ldr";
    if (hdr)
      out["flip_exposures"] = {{"start", number_or_null(exposures.start)},
                               {"stop", number_or_null(exposures.stop)},
                               {"count", exposures.count}};
    else
      out["flip_exposures"] = nullptr;
    out["non_finite_a"] = bad_a;
    out["non_finite_b"] = bad_b;
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << "psnr: " << psnr << "\n"
              << "ssim: " << ssim << "\n"
              << "flip: " << flip << "\n"
              << "flip_kind: " << (hdr ? "hdr" : "ldr") << "\n";
    if (hdr)
      std::cout << "flip_exposures: start " << exposures.start << " stop " << exposures.stop << " count "
                << exposures.count << "\n";
    std::cout << "non_finite_a: " << bad_a << "\n"
              << "non_finite_b: " << bad_b << "\n";
  }
  return kExitOk;
}

}  // namespace fg::cli
