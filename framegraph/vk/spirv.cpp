// SPIR-V reflection: one pass over the instructions collects names, decorations, types,
// variables and specialization constants; the bindings are put together from them at the end.
#include "framegraph/vk/spirv.hpp"

#include <algorithm>
#include <map>

namespace fg::vk {
namespace {

// Opcodes, decorations, storage classes and execution models of the SPIR-V specification.
constexpr std::uint32_t kMagic = 0x07230203;
constexpr std::uint32_t kOpName = 5, kOpEntryPoint = 15, kOpExecutionMode = 16, kOpTypeImage = 25, kOpTypeSampler = 26,
                        kOpTypeSampledImage = 27, kOpTypeArray = 28, kOpTypeRuntimeArray = 29, kOpTypeStruct = 30,
                        kOpTypePointer = 32, kOpSpecConstantTrue = 48, kOpSpecConstantFalse = 49, kOpSpecConstant = 50,
                        kOpVariable = 59, kOpDecorate = 71, kOpMemberDecorate = 72;
constexpr std::uint32_t kDecSpecId = 1, kDecBlock = 2, kDecBufferBlock = 3, kDecNonWritable = 24, kDecNonReadable = 25,
                        kDecBinding = 33, kDecDescriptorSet = 34;
constexpr std::uint32_t kModeLocalSize = 17;
constexpr std::uint32_t kClassUniformConstant = 0, kClassUniform = 2, kClassStorageBuffer = 12;

std::string literal_string(std::span<const std::uint32_t> words) {
  std::string s;
  for (std::uint32_t w : words)
    for (int b = 0; b < 4; ++b) {
      const char c = static_cast<char>((w >> (8 * b)) & 0xffu);
      if (c == '\0') return s;
      s += c;
    }
  return s;
}

struct Decorations {
  std::optional<std::uint32_t> set, binding, spec_id;
  bool non_writable = false, non_readable = false, block = false, buffer_block = false;
};

}  // namespace

std::optional<SpirvInfo> reflect_spirv(std::span<const std::uint32_t> words) {
  if (words.size() < 5 || words[0] != kMagic) return std::nullopt;
  SpirvInfo info;
  bool local_size_seen = false;
  std::map<std::uint32_t, std::string> names;
  std::map<std::uint32_t, Decorations> dec;
  std::map<std::uint32_t, int> struct_members, readonly_members, writeonly_members;
  std::map<std::uint32_t, std::vector<std::uint32_t>> types;  // result id -> its instruction's words
  struct Var {
    std::uint32_t id, type, storage;
  };
  std::vector<Var> vars;
  std::map<std::uint32_t, std::uint32_t> spec_defaults;  // result id -> default bits
  for (std::size_t i = 5; i < words.size();) {
    const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
    if (count == 0 || i + count > words.size()) return std::nullopt;
    const std::span<const std::uint32_t> ins = words.subspan(i, count);
    switch (op) {
      case kOpName:
        if (count >= 3) names[ins[1]] = literal_string(ins.subspan(2));
        break;
      case kOpEntryPoint:
        if (count >= 2)
          info.stage = ins[1] == 5   ? SpirvInfo::Stage::compute
                       : ins[1] == 0 ? SpirvInfo::Stage::vertex
                       : ins[1] == 4 ? SpirvInfo::Stage::fragment
                                     : SpirvInfo::Stage::other;
        break;
      case kOpExecutionMode:
        if (count >= 6 && ins[2] == kModeLocalSize && !local_size_seen) {
          for (int k = 0; k < 3; ++k) info.local_size[k] = std::max(1u, ins[3 + static_cast<std::size_t>(k)]);
          local_size_seen = info.has_local_size = true;
        }
        break;
      case kOpTypeImage:
      case kOpTypeSampler:
      case kOpTypeSampledImage:
      case kOpTypeArray:
      case kOpTypeRuntimeArray:
      case kOpTypeStruct:
      case kOpTypePointer:
        if (count >= 2) types[ins[1]] = {ins.begin(), ins.end()};
        if (op == kOpTypeStruct && count >= 2) struct_members[ins[1]] = static_cast<int>(count) - 2;
        break;
      case kOpSpecConstantTrue:
      case kOpSpecConstantFalse:
        if (count >= 3) spec_defaults[ins[2]] = op == kOpSpecConstantTrue ? 1u : 0u;
        break;
      case kOpSpecConstant:
        if (count >= 4) spec_defaults[ins[2]] = ins[3];
        break;
      case kOpVariable:
        if (count >= 4) vars.push_back({ins[2], ins[1], ins[3]});
        break;
      case kOpDecorate:
        if (count >= 3) {
          Decorations& d = dec[ins[1]];
          const std::uint32_t what = ins[2];
          if (what == kDecSpecId && count >= 4) d.spec_id = ins[3];
          if (what == kDecDescriptorSet && count >= 4) d.set = ins[3];
          if (what == kDecBinding && count >= 4) d.binding = ins[3];
          if (what == kDecNonWritable) d.non_writable = true;
          if (what == kDecNonReadable) d.non_readable = true;
          if (what == kDecBlock) d.block = true;
          if (what == kDecBufferBlock) d.buffer_block = true;
        }
        break;
      case kOpMemberDecorate:
        if (count >= 4) {
          if (ins[3] == kDecNonWritable) ++readonly_members[ins[1]];
          if (ins[3] == kDecNonReadable) ++writeonly_members[ins[1]];
        }
        break;
      default:
        break;
    }
    i += count;
  }
  if (info.stage == SpirvInfo::Stage::compute && !local_size_seen) info.local_size[0] = info.local_size[1] = 8;

  for (const auto& [id, d] : dec)
    if (d.spec_id) {
      const auto it = spec_defaults.find(id);
      info.spec_constants.push_back({*d.spec_id, it == spec_defaults.end() ? 0u : it->second});
    }
  std::sort(info.spec_constants.begin(), info.spec_constants.end(),
            [](const SpirvSpecConstant& a, const SpirvSpecConstant& b) { return a.id < b.id; });
  for (const auto& s : info.spec_constants) {
    if (s.id < kSpecLoopFirst || s.id >= kSpecLoopEnd) continue;
    const int rel = static_cast<int>(s.id - kSpecLoopFirst);
    info.loops.push_back({rel % kMaxLoopMarks, rel / kMaxLoopMarks - 1, s.id});
  }
  std::sort(info.loops.begin(), info.loops.end(),
            [](const SpirvLoopMark& a, const SpirvLoopMark& b) { return a.id < b.id; });

  // Follows pointers and arrays down to what a descriptor holds.
  auto pointee = [&](std::uint32_t type) -> const std::vector<std::uint32_t>* {
    for (int depth = 0; depth < 8; ++depth) {
      const auto it = types.find(type);
      if (it == types.end()) return nullptr;
      const auto& t = it->second;
      const std::uint32_t op = t[0] & 0xffffu;
      if (op == kOpTypePointer && t.size() >= 4) {
        type = t[3];
      } else if ((op == kOpTypeArray || op == kOpTypeRuntimeArray) && t.size() >= 3) {
        type = t[2];
      } else {
        return &t;
      }
    }
    return nullptr;
  };
  for (const Var& v : vars) {
    if (v.storage != kClassUniformConstant && v.storage != kClassUniform && v.storage != kClassStorageBuffer) continue;
    const auto d = dec.find(v.id);
    if (d == dec.end() || !d->second.set || !d->second.binding) continue;
    SpirvBinding b;
    b.set = *d->second.set;
    b.binding = *d->second.binding;
    const auto* t = pointee(v.type);
    const std::uint32_t op = t ? ((*t)[0] & 0xffffu) : 0;
    if (op == kOpTypeSampledImage) {
      b.kind = SpirvBinding::Kind::sampled_image;
      b.writes = false;
    } else if (op == kOpTypeImage && t->size() >= 8) {
      b.kind = (*t)[7] == 2 ? SpirvBinding::Kind::storage_image : SpirvBinding::Kind::sampled_image;
      b.writes = b.kind == SpirvBinding::Kind::storage_image && !d->second.non_writable;
      b.reads = !d->second.non_readable;
    } else if (op == kOpTypeSampler) {
      b.kind = SpirvBinding::Kind::sampler;
      b.writes = false;
    } else if (op == kOpTypeStruct && t->size() >= 2) {
      const std::uint32_t st = (*t)[1];
      const auto sd = dec.find(st);
      const bool buffer_block = sd != dec.end() && sd->second.buffer_block;
      if (v.storage == kClassStorageBuffer || buffer_block) {
        b.kind = SpirvBinding::Kind::storage_buffer;
        const int members = struct_members[st];
        b.writes = !(members > 0 && readonly_members[st] >= members) && !d->second.non_writable;
        b.reads = !(members > 0 && writeonly_members[st] >= members) && !d->second.non_readable;
      } else {
        b.kind = SpirvBinding::Kind::uniform_buffer;
        b.writes = false;
      }
      if (const auto n = names.find(st); n != names.end()) b.name = n->second;
    }
    if (const auto n = names.find(v.id); n != names.end() && !n->second.empty()) b.name = n->second;
    info.bindings.push_back(std::move(b));
  }
  std::sort(info.bindings.begin(), info.bindings.end(), [](const SpirvBinding& a, const SpirvBinding& b) {
    return a.set != b.set ? a.set < b.set : a.binding < b.binding;
  });
  return info;
}

}  // namespace fg::vk
