// SPIR-V reflection: one pass over the instructions collects names, decorations, types,
// variables and specialization constants; the bindings are put together from them at the end.
#include "framegraph/vk/spirv.hpp"

#include <algorithm>
#include <map>

namespace fg::vk {
namespace {

// Opcodes, decorations, storage classes and execution models of the SPIR-V specification.
constexpr std::uint32_t kMagic = 0x07230203;
constexpr std::uint32_t kOpName = 5, kOpEntryPoint = 15, kOpExecutionMode = 16, kOpTypeBool = 20, kOpTypeInt = 21,
                        kOpTypeFloat = 22, kOpTypeVector = 23, kOpTypeMatrix = 24, kOpTypeImage = 25,
                        kOpTypeSampler = 26, kOpTypeSampledImage = 27, kOpTypeArray = 28, kOpTypeRuntimeArray = 29,
                        kOpTypeStruct = 30, kOpTypePointer = 32, kOpConstant = 43, kOpSpecConstantTrue = 48,
                        kOpSpecConstantFalse = 49, kOpSpecConstant = 50, kOpVariable = 59, kOpDecorate = 71,
                        kOpMemberDecorate = 72;
constexpr std::uint32_t kDecSpecId = 1, kDecBlock = 2, kDecBufferBlock = 3, kDecArrayStride = 6, kDecMatrixStride = 7,
                        kDecNonWritable = 24, kDecNonReadable = 25, kDecBinding = 33, kDecDescriptorSet = 34,
                        kDecOffset = 35;
constexpr std::uint32_t kModeLocalSize = 17;
constexpr std::uint32_t kClassUniformConstant = 0, kClassUniform = 2, kClassPushConstant = 9, kClassStorageBuffer = 12;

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
  std::optional<std::uint32_t> set, binding, spec_id, array_stride;
  bool non_writable = false, non_readable = false, block = false, buffer_block = false;
};

struct Member {
  std::optional<std::uint32_t> offset, matrix_stride;
};

// What one pass over the instructions collects; the facts are put together from it afterwards.
struct Module {
  SpirvInfo info;
  bool local_size_seen = false;
  std::map<std::uint32_t, std::string> names;
  std::map<std::uint32_t, Decorations> dec;
  std::map<std::uint32_t, std::map<std::uint32_t, Member>> members;  // struct -> member index -> layout
  std::map<std::uint32_t, int> struct_members, readonly_members, writeonly_members;
  std::map<std::uint32_t, std::vector<std::uint32_t>> types;  // result id -> its instruction's words
  std::map<std::uint32_t, std::uint32_t> constants;           // 32-bit OpConstant values (array lengths)
  struct Var {
    std::uint32_t id, type, storage;
  };
  std::vector<Var> vars;
  std::map<std::uint32_t, std::uint32_t> spec_defaults;  // result id -> default bits

  const std::vector<std::uint32_t>* type(std::uint32_t id) const {
    const auto it = types.find(id);
    return it == types.end() ? nullptr : &it->second;
  }
};

std::uint32_t opcode(const std::vector<std::uint32_t>& t) { return t[0] & 0xffffu; }

void read_decoration(Module& m, std::span<const std::uint32_t> ins) {
  Decorations& d = m.dec[ins[1]];
  const std::uint32_t what = ins[2];
  const std::optional<std::uint32_t> arg = ins.size() >= 4 ? std::optional(ins[3]) : std::nullopt;
  if (what == kDecSpecId) d.spec_id = arg;
  if (what == kDecDescriptorSet) d.set = arg;
  if (what == kDecBinding) d.binding = arg;
  if (what == kDecArrayStride) d.array_stride = arg;
  if (what == kDecNonWritable) d.non_writable = true;
  if (what == kDecNonReadable) d.non_readable = true;
  if (what == kDecBlock) d.block = true;
  if (what == kDecBufferBlock) d.buffer_block = true;
}

void read_member_decoration(Module& m, std::span<const std::uint32_t> ins) {
  const std::uint32_t what = ins[3];
  if (what == kDecNonWritable) ++m.readonly_members[ins[1]];
  if (what == kDecNonReadable) ++m.writeonly_members[ins[1]];
  if (ins.size() >= 5 && what == kDecOffset) m.members[ins[1]][ins[2]].offset = ins[4];
  if (ins.size() >= 5 && what == kDecMatrixStride) m.members[ins[1]][ins[2]].matrix_stride = ins[4];
}

void read_instruction(Module& m, std::uint32_t op, std::span<const std::uint32_t> ins) {
  const std::size_t count = ins.size();
  switch (op) {
    case kOpName:
      if (count >= 3) m.names[ins[1]] = literal_string(ins.subspan(2));
      break;
    case kOpEntryPoint:
      if (count >= 2)
        m.info.stage = ins[1] == 5   ? SpirvInfo::Stage::compute
                       : ins[1] == 0 ? SpirvInfo::Stage::vertex
                       : ins[1] == 4 ? SpirvInfo::Stage::fragment
                                     : SpirvInfo::Stage::other;
      break;
    case kOpExecutionMode:
      if (count >= 6 && ins[2] == kModeLocalSize && !m.local_size_seen) {
        for (int k = 0; k < 3; ++k) m.info.local_size[k] = std::max(1u, ins[3 + static_cast<std::size_t>(k)]);
        m.local_size_seen = m.info.has_local_size = true;
      }
      break;
    case kOpTypeBool:
    case kOpTypeInt:
    case kOpTypeFloat:
    case kOpTypeVector:
    case kOpTypeMatrix:
    case kOpTypeImage:
    case kOpTypeSampler:
    case kOpTypeSampledImage:
    case kOpTypeArray:
    case kOpTypeRuntimeArray:
    case kOpTypeStruct:
    case kOpTypePointer:
      if (count >= 2) m.types[ins[1]] = {ins.begin(), ins.end()};
      if (op == kOpTypeStruct && count >= 2) m.struct_members[ins[1]] = static_cast<int>(count) - 2;
      break;
    case kOpConstant:
      if (count == 4) m.constants[ins[2]] = ins[3];
      break;
    case kOpSpecConstantTrue:
    case kOpSpecConstantFalse:
      if (count >= 3) m.spec_defaults[ins[2]] = op == kOpSpecConstantTrue ? 1u : 0u;
      break;
    case kOpSpecConstant:
      if (count >= 4) m.spec_defaults[ins[2]] = ins[3];
      break;
    case kOpVariable:
      if (count >= 4) m.vars.push_back({ins[2], ins[1], ins[3]});
      break;
    case kOpDecorate:
      if (count >= 3) read_decoration(m, ins);
      break;
    case kOpMemberDecorate:
      if (count >= 4) read_member_decoration(m, ins);
      break;
    default:
      break;
  }
}

void add_spec_constants(Module& m) {
  SpirvInfo& info = m.info;
  for (const auto& [id, d] : m.dec)
    if (d.spec_id) {
      const auto it = m.spec_defaults.find(id);
      info.spec_constants.push_back({*d.spec_id, it == m.spec_defaults.end() ? 0u : it->second});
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
}

// What a descriptor variable of pointer type `type` holds (through the pointer and, when the
// binding is an array of descriptors, that array, whose length goes to `count`).
const std::vector<std::uint32_t>* descriptor_type(const Module& m, std::uint32_t type, std::uint32_t& count) {
  count = 1;
  const auto* t = m.type(type);
  if (t && opcode(*t) == kOpTypePointer && t->size() >= 4) t = m.type((*t)[3]);
  if (t && (opcode(*t) == kOpTypeArray || opcode(*t) == kOpTypeRuntimeArray) && t->size() >= 3) {
    count = 0;
    if (opcode(*t) == kOpTypeArray && t->size() >= 4)
      if (const auto c = m.constants.find((*t)[3]); c != m.constants.end()) count = c->second;
    t = m.type((*t)[2]);
  }
  return t;
}

SpirvBinding binding_of(const Module& m, const Module::Var& v, const Decorations& d) {
  SpirvBinding b;
  b.set = *d.set;
  b.binding = *d.binding;
  const auto* t = descriptor_type(m, v.type, b.count);
  const std::uint32_t op = t ? opcode(*t) : 0;
  if (op == kOpTypeSampledImage) {
    b.kind = SpirvBinding::Kind::sampled_image;
    b.writes = false;
    if (t->size() >= 3)
      if (const auto* image = m.type((*t)[2]); image && image->size() >= 8) {
        b.arrayed = (*image)[5] == 1;
        b.cube = (*image)[3] == 3;  // Dim Cube
      }
  } else if (op == kOpTypeImage && t->size() >= 8) {
    b.kind = (*t)[7] == 2 ? SpirvBinding::Kind::storage_image : SpirvBinding::Kind::sampled_image;
    b.writes = b.kind == SpirvBinding::Kind::storage_image && !d.non_writable;
    b.reads = !d.non_readable;
    b.arrayed = (*t)[5] == 1;
    b.cube = (*t)[3] == 3;
  } else if (op == kOpTypeSampler) {
    b.kind = SpirvBinding::Kind::sampler;
    b.writes = false;
  } else if (op == kOpTypeStruct && t->size() >= 2) {
    const std::uint32_t st = (*t)[1];
    const auto sd = m.dec.find(st);
    const bool buffer_block = sd != m.dec.end() && sd->second.buffer_block;
    if (v.storage == kClassStorageBuffer || buffer_block) {
      b.kind = SpirvBinding::Kind::storage_buffer;
      const auto at = [](const std::map<std::uint32_t, int>& counts, std::uint32_t id) {
        const auto it = counts.find(id);
        return it == counts.end() ? 0 : it->second;
      };
      const int members = at(m.struct_members, st);
      b.writes = !(members > 0 && at(m.readonly_members, st) >= members) && !d.non_writable;
      b.reads = !(members > 0 && at(m.writeonly_members, st) >= members) && !d.non_readable;
    } else {
      b.kind = SpirvBinding::Kind::uniform_buffer;
      b.writes = false;
    }
    if (const auto n = m.names.find(st); n != m.names.end()) b.name = n->second;
  }
  if (const auto n = m.names.find(v.id); n != m.names.end() && !n->second.empty()) b.name = n->second;
  return b;
}

void add_bindings(Module& m) {
  for (const auto& v : m.vars) {
    if (v.storage != kClassUniformConstant && v.storage != kClassUniform && v.storage != kClassStorageBuffer) continue;
    const auto d = m.dec.find(v.id);
    if (d == m.dec.end() || !d->second.set || !d->second.binding) continue;
    m.info.bindings.push_back(binding_of(m, v, d->second));
  }
  std::sort(m.info.bindings.begin(), m.info.bindings.end(), [](const SpirvBinding& a, const SpirvBinding& b) {
    return a.set != b.set ? a.set < b.set : a.binding < b.binding;
  });
}

// The bytes from a value of `type`'s start to the end of its last byte, under the offsets and
// strides the module decorates it with; `matrix_stride` is the member's, for a matrix.
std::uint32_t type_bytes(const Module& m, std::uint32_t type, std::optional<std::uint32_t> matrix_stride, int depth) {
  const auto* t = m.type(type);
  if (!t || depth > 16) return 0;
  switch (opcode(*t)) {
    case kOpTypeBool:
      return 4;
    case kOpTypeInt:
    case kOpTypeFloat:
      return t->size() >= 3 ? (*t)[2] / 8 : 0;
    case kOpTypeVector:
      return t->size() >= 4 ? (*t)[3] * type_bytes(m, (*t)[2], std::nullopt, depth + 1) : 0;
    case kOpTypeMatrix: {
      if (t->size() < 4 || (*t)[3] == 0) return 0;
      const std::uint32_t column = type_bytes(m, (*t)[2], std::nullopt, depth + 1);
      return ((*t)[3] - 1) * matrix_stride.value_or(column) + column;
    }
    case kOpTypeArray: {
      if (t->size() < 4) return 0;
      const auto len = m.constants.find((*t)[3]);
      const std::uint32_t elem = type_bytes(m, (*t)[2], matrix_stride, depth + 1);
      if (len == m.constants.end() || len->second == 0) return 0;
      const auto d = m.dec.find(type);
      const std::uint32_t stride = d != m.dec.end() && d->second.array_stride ? *d->second.array_stride : elem;
      return (len->second - 1) * stride + elem;
    }
    case kOpTypeStruct: {
      std::uint32_t end = 0;
      const auto layout = m.members.find(type);
      for (std::uint32_t i = 0; i + 2 < t->size(); ++i) {
        Member mem;
        if (layout != m.members.end())
          if (const auto it = layout->second.find(i); it != layout->second.end()) mem = it->second;
        end = std::max(end, mem.offset.value_or(end) + type_bytes(m, (*t)[i + 2], mem.matrix_stride, depth + 1));
      }
      return end;
    }
    default:
      return 0;
  }
}

void add_push_constants(Module& m) {
  for (const auto& v : m.vars) {
    if (v.storage != kClassPushConstant) continue;
    const auto* ptr = m.type(v.type);
    if (ptr && opcode(*ptr) == kOpTypePointer && ptr->size() >= 4)
      m.info.push_constant_bytes = std::max(m.info.push_constant_bytes, type_bytes(m, (*ptr)[3], std::nullopt, 0));
  }
}

}  // namespace

std::optional<SpirvInfo> reflect_spirv(std::span<const std::uint32_t> words) {
  if (words.size() < 5 || words[0] != kMagic) return std::nullopt;
  Module m;
  for (std::size_t i = 5; i < words.size();) {
    const std::uint32_t count = words[i] >> 16, op = words[i] & 0xffffu;
    if (count == 0 || i + count > words.size()) return std::nullopt;
    read_instruction(m, op, words.subspan(i, count));
    i += count;
  }
  if (m.info.stage == SpirvInfo::Stage::compute && !m.local_size_seen) m.info.local_size[0] = m.info.local_size[1] = 8;
  add_spec_constants(m);
  add_bindings(m);
  add_push_constants(m);
  return std::move(m.info);
}

}  // namespace fg::vk
