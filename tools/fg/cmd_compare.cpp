// `fg compare A B`: image-quality numbers for a capture against a reference.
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

}  // namespace

int run_compare(const CompareArgs& args) {
  if (!std::isfinite(args.ppd) || args.ppd <= 0.0) {
    std::cerr << "fg: --ppd takes a positive number of pixels per degree (got " << args.ppd << ")\n";
    return kExitUsage;
  }
  Diagnostics diags;
  const std::optional<io::Image> a = io::read_image(args.a, diags);
  const std::optional<io::Image> b = io::read_image(args.b, diags);
  if (!a || !b || !metrics::comparable(*a, *b, diags, args.a, args.b)) {
    std::cerr << diags.format();
    std::cerr << "fg: cannot compare '" << args.a << "' and '" << args.b << "'\n";
    return kExitInvalid;
  }
  std::cerr << diags.format();  // warnings from the readers, if any

  io::Image error_map;
  const double psnr = metrics::psnr(*a, *b);
  const double ssim = metrics::ssim(*a, *b);
  const double flip = metrics::flip(*a, *b, args.ppd, &error_map);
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
    out["non_finite_a"] = bad_a;
    out["non_finite_b"] = bad_b;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "psnr: " << psnr << "\n"
              << "ssim: " << ssim << "\n"
              << "flip: " << flip << "\n"
              << "non_finite_a: " << bad_a << "\n"
              << "non_finite_b: " << bad_b << "\n";
  }
  return kExitOk;
}

}  // namespace fg::cli
