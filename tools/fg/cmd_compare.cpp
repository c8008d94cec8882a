// `fg compare A B`: image-quality numbers for a capture against a reference.
//
// FLIP comes in two kinds. LDR-FLIP compares display values (what a PNG stores); HDR-FLIP compares
// linear HDR values (what an EXR stores) over a range of exposures. `--flip auto` picks hdr when
// either file is an EXR (by its magic bytes: io::read_image reports the container) and ldr for two PNGs. Each
// input is brought to what the chosen kind takes: for hdr a PNG is sRGB-decoded to linear, for ldr
// an EXR is display-encoded (metrics::display_encode: Reinhard, then sRGB). PSNR and SSIM always
// see the values as read.
//
// Only the colour channels are compared, however each file stores them: an RGB reference against
// an RGBA capture compares RGB, and a grey image against a colour one compares RGB with the grey
// repeated. Alpha is ignored unless --alpha asks for it (then both need it, and its PSNR is
// reported apart). The output says which channels were compared.
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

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

// The colour channels of `image` (1: grey, 3: RGB), without alpha.
std::uint32_t colour_channels(const io::Image& image) { return image.channels >= 3 ? 3 : 1; }

// `image`'s colour channels alone, as `want` channels (a grey image repeated into RGB when 3).
io::Image colour_only(const io::Image& image, std::uint32_t want) {
  const std::uint32_t have = colour_channels(image);
  io::Image out{image.width, image.height, want, {}};
  const std::size_t count = std::size_t{image.width} * image.height;
  out.pixels.resize(count * want);
  for (std::size_t i = 0; i < count; ++i)
    for (std::uint32_t c = 0; c < want; ++c) out.pixels[i * want + c] = image.pixels[i * image.channels + (have == 1 ? 0 : c)];
  return out;
}

// `image`'s alpha as a grey image; only for an image that has one (2 or 4 channels).
io::Image alpha_only(const io::Image& image) {
  io::Image out{image.width, image.height, 1, {}};
  const std::size_t count = std::size_t{image.width} * image.height;
  for (std::size_t i = 0; i < count; ++i) out.pixels.push_back(image.pixels[i * image.channels + image.channels - 1]);
  return out;
}

bool has_alpha(const io::Image& image) { return image.channels == 2 || image.channels == 4; }

const char* channel_names(std::uint32_t colour) { return colour == 3 ? "rgb" : "grey"; }

}  // namespace

int run_compare(const CompareArgs& args) {
  if (!(args.ppd >= metrics::kMinPixelsPerDegree && args.ppd <= metrics::kMaxPixelsPerDegree)) {
    std::cerr << "fg: --ppd takes 1..250 pixels per degree (got " << args.ppd << ")\n";
    return kExitUsage;
  }
  Diagnostics diags;
  io::FileKind a_kind = io::FileKind::png, b_kind = io::FileKind::png;
  const std::optional<io::Image> read_a = io::read_image(args.a, diags, &a_kind);
  const std::optional<io::Image> read_b = io::read_image(args.b, diags, &b_kind);
  const bool read_ok = read_a && read_b && metrics::well_formed(*read_a, args.a, diags) &&
                       metrics::well_formed(*read_b, args.b, diags);
  if (read_ok && args.alpha)
    for (const auto& [image, name] : {std::pair{&*read_a, &args.a}, std::pair{&*read_b, &args.b}})
      if (!has_alpha(*image))
        diags.error({*name, 0, 0}, "--alpha compares alpha, but this image has none (" +
                                       std::to_string(image->channels) + " channel(s))",
                    "leave out --alpha to compare the colour channels alone");
  // Both as their colour channels, RGB when either has colour.
  const std::uint32_t colour = read_ok ? std::max(colour_channels(*read_a), colour_channels(*read_b)) : 3;
  std::optional<io::Image> a, b;
  if (read_ok) a = colour_only(*read_a, colour), b = colour_only(*read_b, colour);
  if (!a || !b || diags.has_errors() || !metrics::comparable(*a, *b, diags, args.a, args.b)) {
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
  const std::size_t bad_a = metrics::non_finite(*read_a);
  const std::size_t bad_b = metrics::non_finite(*read_b);
  const double alpha_psnr = args.alpha ? metrics::psnr(alpha_only(*read_a), alpha_only(*read_b)) : 0.0;
  // What was compared, and what each input had that was not.
  std::string channels = channel_names(colour);
  if (args.alpha) channels += "+alpha";
  std::vector<std::string> ignored;
  for (const auto& [image, name] : {std::pair{&*read_a, &args.a}, std::pair{&*read_b, &args.b}}) {
    if (has_alpha(*image) && !args.alpha) ignored.push_back("alpha of " + *name);
    if (colour_channels(*image) < colour) ignored.push_back("grey " + *name + " repeated into rgb");
  }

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
    out["channels"] = channels;
    out["channel_notes"] = ignored;
    if (args.alpha) out["alpha_psnr"] = number_or_null(alpha_psnr);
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
    std::cout << "channels: " << channels;
    for (std::size_t i = 0; i < ignored.size(); ++i) std::cout << (i == 0 ? " (" : "; ") << ignored[i];
    std::cout << (ignored.empty() ? "" : ")") << "\n";
    if (args.alpha) std::cout << "alpha_psnr: " << alpha_psnr << "\n";
    std::cout << "non_finite_a: " << bad_a << "\n"
              << "non_finite_b: " << bad_b << "\n";
  }
  return kExitOk;
}

}  // namespace fg::cli
