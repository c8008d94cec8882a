#pragma once
// The `fg` subcommands, one function each.

#include <cstdint>
#include <string>

#include "framegraph/registry/registry.hpp"

namespace fg::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;
inline constexpr int kExitUsage = 2;

struct PlanArgs {
  std::string graph;
  bool json = false;
  bool dot = false;
  std::string size;
  bool no_alias = false;
  std::uint64_t max_heap_bytes = 0;
};

struct PassesArgs {
  std::string type;
  bool json = false;
};

/// `fg plan` (validate_only false) and `fg validate` (true).
int run_plan(const PlanArgs& args, const Registry& reg, bool validate_only);
/// `fg passes [TYPE]`.
int run_passes(const PassesArgs& args, const Registry& reg);
/// Parses `WxH`; false when malformed.
bool parse_size(const std::string& s, Extent2D& out);

}  // namespace fg::cli
