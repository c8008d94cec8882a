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
//
// Limits and memory: an input may hold at most kMaxComparePixels pixels (8192 x 8192), checked
// from its header before any pixel is decoded, and the whole comparison stays under 64 bytes per
// pixel (two RGB inputs as float, the error map, and FLIP and SSIM run band by band of rows). Inputs
// are read as regular files only (a FIFO or a device is refused). NaN or infinite pixels in either
// input are counted and make the command fail (exit 1): their samples are scored as 0, so two
// all-NaN images would otherwise pass as identical. An EXR holding only alpha is refused. The heat
// map is a PNG (the colour ramp) or, for an .exr path, the error values themselves (one channel,
// float), and may not be one of the inputs (compared by file identity, not by name).
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <utility>
#include <vector>

#include "framegraph/io/image.hpp"
#include "framegraph/metrics/metrics.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {

namespace {

// The most pixels one input may hold; with at most 64 bytes a pixel, 4 GiB of memory.
constexpr std::uint64_t kMaxComparePixels = std::uint64_t{8192} * 8192;

// JSON has no infinity: an identical pair's PSNR is written as null (text output says "inf").
nlohmann::ordered_json number_or_null(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

// sRGB-encoded values (a PNG's) to linear, in place; alpha (channel 1 of 2, channel 3 of 4) is kept.
void srgb_decode(io::Image& image) {
  const std::size_t ch = image.channels;
  const std::size_t colour = ch == 2 || ch == 4 ? ch - 1 : ch;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (i % ch >= colour) continue;
    image.pixels[i] = static_cast<float>(io::srgb_decode(image.pixels[i]));
  }
}

// The colour channels of `image` (1: grey, 3: RGB), without alpha.
std::uint32_t colour_channels(const io::Image& image) { return image.channels >= 3 ? 3 : 1; }

// `image`'s colour channels alone, as `want` channels (a grey image repeated into RGB when 3).
// Dropping alpha happens in place, so no second copy of the image is held.
io::Image colour_only(io::Image image, std::uint32_t want) {
  const std::uint32_t have = colour_channels(image), ch = image.channels;
  const std::size_t count = std::size_t{image.width} * image.height;
  if (ch == want) return image;
  if (want < ch) {
    // Each write lands at or before the sample it copies, and after every sample still to be read.
    for (std::size_t i = 0; i < count; ++i)
      for (std::uint32_t c = 0; c < want; ++c) image.pixels[i * want + c] = image.pixels[i * ch + (have == 1 ? 0 : c)];
    image.pixels.resize(count * want);
    image.pixels.shrink_to_fit();
    image.channels = want;
    return image;
  }
  io::Image out{image.width, image.height, want, {}};
  out.pixels.resize(count * want);
  for (std::size_t i = 0; i < count; ++i)
    for (std::uint32_t c = 0; c < want; ++c) out.pixels[i * want + c] = image.pixels[i * ch];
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

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Why the heat map cannot go to `args.heatmap`, or empty: an extension no writer has, or the
// path of an input (checked by file identity, so another spelling or a link counts too).
std::string heatmap_problem(const CompareArgs& args) {
  const std::string ext = lower_extension(args.heatmap);
  if (ext != ".png" && ext != ".exr")
    return "--heatmap writes a PNG (.png) or an OpenEXR file (.exr); '" + args.heatmap + "' has neither extension";
  for (const std::string* input : {&args.a, &args.b}) {
    std::error_code ec;
    if (std::filesystem::equivalent(args.heatmap, *input, ec))
      return "--heatmap '" + args.heatmap + "' is the input '" + *input + "'; refusing to overwrite it";
  }
  return {};
}

// One input as read, and what the output says about it.
struct Input {
  std::optional<io::Image> image;
  io::ImageFileInfo info;
  std::size_t non_finite = 0;
  bool alpha = false;
  std::uint32_t colour = 1;
};

Input read_input(const std::string& path, Diagnostics& diags) {
  Input in;
  in.image = io::read_image(path, diags, io::ReadImageOptions{kMaxComparePixels}, &in.info);
  if (!in.image || !metrics::well_formed(*in.image, path, diags)) {
    in.image.reset();
    return in;
  }
  if (in.info.alpha_only) {
    diags.error({path, 0, 0}, "the EXR holds only an alpha channel (A): there is no colour to compare",
                "store the values as Y (grey) or R, G, B");
    in.image.reset();
    return in;
  }
  in.non_finite = metrics::non_finite(*in.image);
  in.alpha = has_alpha(*in.image);
  in.colour = colour_channels(*in.image);
  return in;
}

struct Scores {
  double psnr = 0.0, ssim = 0.0, flip = 0.0, alpha_psnr = 0.0;
  bool hdr = false;
  metrics::HdrFlipExposures exposures;
  io::Image error_map;
};

// Every score; consumes the images (they are converted in place for FLIP).
Scores score(io::Image a, io::Image b, bool a_exr, bool b_exr, const CompareArgs& args) {
  Scores s;
  s.hdr = args.flip == "hdr" || (args.flip == "auto" && (a_exr || b_exr));
  s.psnr = metrics::psnr(a, b);
  s.ssim = metrics::ssim(a, b);
  if (s.hdr) {
    if (!a_exr) srgb_decode(a);
    if (!b_exr) srgb_decode(b);
    s.flip = metrics::hdr_flip(a, b, args.ppd, &s.error_map, &s.exposures);
  } else {
    if (a_exr) metrics::display_encode_in_place(a);
    if (b_exr) metrics::display_encode_in_place(b);
    s.flip = metrics::flip(a, b, args.ppd, &s.error_map);
  }
  return s;
}

bool write_heatmap(const std::string& path, const io::Image& error_map) {
  Diagnostics diags;
  const bool ok = lower_extension(path) == ".exr"
                      ? io::write_exr(path, error_map, diags, {io::ExrPixelType::float32, io::ExrCompression::zip})
                      : io::write_png(path, metrics::heat_map(error_map), diags);
  if (!ok) std::cerr << diags.format() << "fg: cannot write the heat map '" << path << "'\n";
  return ok;
}

void print(const Scores& s, const std::string& channels, const std::vector<std::string>& ignored, const Input& a,
           const Input& b, const CompareArgs& args) {
  if (args.json) {
    nlohmann::ordered_json out;
    out["psnr"] = number_or_null(s.psnr);
    out["ssim"] = number_or_null(s.ssim);
    out["flip"] = number_or_null(s.flip);
    out["flip_kind"] = s.hdr ? "hdr" : "ldr";
    if (s.hdr)
      out["flip_exposures"] = {{"start", number_or_null(s.exposures.start)},
                               {"stop", number_or_null(s.exposures.stop)},
                               {"count", s.exposures.count}};
    else
      out["flip_exposures"] = nullptr;
    out["channels"] = channels;
    out["channel_notes"] = ignored;
    if (args.alpha) out["alpha_psnr"] = number_or_null(s.alpha_psnr);
    out["non_finite_a"] = a.non_finite;
    out["non_finite_b"] = b.non_finite;
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return;
  }
  std::cout << "psnr: " << s.psnr << "\n"
            << "ssim: " << s.ssim << "\n"
            << "flip: " << s.flip << "\n"
            << "flip_kind: " << (s.hdr ? "hdr" : "ldr") << "\n";
  if (s.hdr)
    std::cout << "flip_exposures: start " << s.exposures.start << " stop " << s.exposures.stop << " count "
              << s.exposures.count << "\n";
  std::cout << "channels: " << channels;
  for (std::size_t i = 0; i < ignored.size(); ++i) std::cout << (i == 0 ? " (" : "; ") << ignored[i];
  std::cout << (ignored.empty() ? "" : ")") << "\n";
  if (args.alpha) std::cout << "alpha_psnr: " << s.alpha_psnr << "\n";
  std::cout << "non_finite_a: " << a.non_finite << "\n"
            << "non_finite_b: " << b.non_finite << "\n";
}

}  // namespace

int run_compare(const CompareArgs& args) {
  if (!(args.ppd >= metrics::kMinPixelsPerDegree && args.ppd <= metrics::kMaxPixelsPerDegree)) {
    std::cerr << "fg: --ppd takes 1..250 pixels per degree (got " << args.ppd << ")\n";
    return kExitUsage;
  }
  if (!args.heatmap.empty())
    if (const std::string why = heatmap_problem(args); !why.empty()) {
      std::cerr << "fg: " << why << "\n";
      return kExitUsage;
    }
  Diagnostics diags;
  Input a = read_input(args.a, diags);
  Input b = read_input(args.b, diags);
  const bool read_ok = a.image && b.image;
  if (read_ok && args.alpha)
    for (const auto& [in, name] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}})
      if (!in->alpha)
        diags.error({*name, 0, 0},
                    "--alpha compares alpha, but this image has none (" + std::to_string(in->image->channels) +
                        " channel(s))",
                    "leave out --alpha to compare the colour channels alone");
  auto fail = [&] {
    std::cerr << diags.format();
    std::cerr << "fg: cannot compare '" << args.a << "' and '" << args.b << "'\n";
    return kExitInvalid;
  };
  if (!read_ok || diags.has_errors()) return fail();
  const double alpha_psnr = args.alpha ? metrics::psnr(alpha_only(*a.image), alpha_only(*b.image)) : 0.0;
  // Both as their colour channels, RGB when either has colour; what was compared, and what each
  // input had that was not.
  const std::uint32_t colour = std::max(a.colour, b.colour);
  std::string channels = channel_names(colour);
  if (args.alpha) channels += "+alpha";
  std::vector<std::string> ignored;
  for (const auto& [in, name] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}}) {
    if (in->alpha && !args.alpha) ignored.push_back("alpha of " + *name);
    if (in->colour < colour) ignored.push_back("grey " + *name + " repeated into rgb");
  }
  const bool a_exr = a.info.kind == io::FileKind::exr, b_exr = b.info.kind == io::FileKind::exr;
  io::Image ca = colour_only(std::move(*a.image), colour);
  a.image.reset();
  io::Image cb = colour_only(std::move(*b.image), colour);
  b.image.reset();
  if (!metrics::comparable(ca, cb, diags, args.a, args.b)) return fail();
  std::cerr << diags.format();  // warnings from the readers, if any
  Scores s = score(std::move(ca), std::move(cb), a_exr, b_exr, args);
  s.alpha_psnr = alpha_psnr;
  if (!args.heatmap.empty() && !write_heatmap(args.heatmap, s.error_map)) return kExitInvalid;
  print(s, channels, ignored, a, b, args);
  // Non-finite samples score as 0 on both sides, so two all-NaN images look identical: that is
  // never a pass.
  bool poisoned = false;
  for (const auto& [in, name] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}})
    if (in->non_finite > 0) {
      std::cerr << "fg: '" << *name << "' has " << in->non_finite
                << " pixel(s) holding NaN or infinity; their samples were scored as 0, so the scores do not "
                   "describe them\n";
      poisoned = true;
    }
  return poisoned ? kExitInvalid : kExitOk;
}

}  // namespace fg::cli
