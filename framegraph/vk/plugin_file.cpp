#include "framegraph/vk/plugin_file.hpp"

#include <elf.h>
#include <link.h>  // ElfW: this program's own ELF class

#include <cstdint>
#include <cstring>
#include <vector>

#include "framegraph/core/read.hpp"

namespace fg::vk {
namespace {

// The machine this program was built for, as e_machine says it; 0 where this table does not know
// the architecture (the machine is then left for dlopen to check).
constexpr std::uint16_t kNativeMachine =
#if defined(__x86_64__)
    EM_X86_64;
#elif defined(__aarch64__)
    EM_AARCH64;
#elif defined(__i386__)
    EM_386;
#elif defined(__arm__)
    EM_ARM;
#elif defined(__riscv)
    EM_RISCV;
#elif defined(__powerpc64__)
    EM_PPC64;
#elif defined(__s390x__)
    EM_S390;
#else
    0;
#endif

std::string machine_name(unsigned m) {
  switch (m) {
    case EM_X86_64:
      return "x86-64";
    case EM_AARCH64:
      return "AArch64";
    case EM_386:
      return "x86 (32-bit)";
    case EM_ARM:
      return "ARM (32-bit)";
    case EM_RISCV:
      return "RISC-V";
    case EM_PPC64:
      return "PowerPC 64";
    case EM_S390:
      return "s390";
    default:
      return "machine " + std::to_string(m);
  }
}

std::string type_name(unsigned t) {
  switch (t) {
    case ET_REL:
      return "a relocatable object (.o)";
    case ET_EXEC:
      return "an executable";
    case ET_CORE:
      return "a core dump";
    default:
      return "an ELF file of type " + std::to_string(t);
  }
}

// The ELF header's own fields: class, byte order, type, machine.
std::string header_problem(const ElfW(Ehdr) & h) {
  if (std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0) return "it is not an ELF file (a shared library for this system)";
  const int bits = sizeof(void*) * 8;
  if (h.e_ident[EI_CLASS] != (bits == 64 ? ELFCLASS64 : ELFCLASS32))
    return std::string("it is a ") + (h.e_ident[EI_CLASS] == ELFCLASS64 ? "64" : "32") +
           "-bit ELF file, and this program is " + std::to_string(bits) + "-bit";
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (h.e_ident[EI_DATA] != ELFDATA2LSB) return "its byte order is big-endian, and this machine's is little-endian";
#else
  if (h.e_ident[EI_DATA] != ELFDATA2MSB) return "its byte order is little-endian, and this machine's is big-endian";
#endif
  if (h.e_type != ET_DYN) return "it is " + type_name(h.e_type) + ", not a shared object";
  if (kNativeMachine != 0 && h.e_machine != kNativeMachine)
    return "it is built for " + machine_name(h.e_machine) + ", and this machine is " + machine_name(kNativeMachine);
  return {};
}

// The program headers: where they are, and that every segment's bytes lie inside the file (a
// segment past the end is what makes a truncated library fault with SIGBUS once mapped).
std::string segments_problem(const RegularFile& f, const ElfW(Ehdr) & h) {
  const std::uint64_t size = f.size();
  if (h.e_phnum == 0 || h.e_phnum == PN_XNUM) return "its program header table is empty or of an unsupported size";
  if (h.e_phentsize != sizeof(ElfW(Phdr))) return "its program headers are not of this ELF class's size";
  const std::uint64_t table_end = std::uint64_t{h.e_phoff} + std::uint64_t{h.e_phnum} * sizeof(ElfW(Phdr));
  if (h.e_phoff > size || table_end > size)
    return "it is truncated: its program headers end at byte " + std::to_string(table_end) + ", and the file has " +
           std::to_string(size);
  std::vector<ElfW(Phdr)> ph(h.e_phnum);
  if (!f.read_at(ph.data(), ph.size() * sizeof(ElfW(Phdr)), h.e_phoff)) return "its program headers cannot be read";
  for (std::size_t i = 0; i < ph.size(); ++i) {
    const std::uint64_t off = ph[i].p_offset, len = ph[i].p_filesz;
    if (off > size || len > size - off)
      return "it is truncated: program header " + std::to_string(i) + " covers bytes up to " +
             std::to_string(off + len) + ", and the file has " + std::to_string(size);
  }
  return {};
}

}  // namespace

std::string plugin_file_problem(const std::string& path) {
  if (path.empty()) return "an empty path names no file";
  std::string problem = regular_file_problem(path);
  if (!problem.empty()) {
    const std::string prefix = "cannot read: ";
    return problem.rfind(prefix, 0) == 0 ? problem.substr(prefix.size()) : problem;
  }
  // Opened without blocking and checked again on the descriptor, in case the name now leads
  // elsewhere.
  const RegularFile f(path);
  if (!f.ok()) return f.problem();
  ElfW(Ehdr) h{};
  if (f.size() < sizeof h)
    return "it is " + std::to_string(f.size()) + " bytes, too short for an ELF header (" + std::to_string(sizeof h) +
           " bytes): not a shared library, or truncated";
  if (!f.read_at(&h, sizeof h, 0)) return "its ELF header cannot be read";
  if (problem = header_problem(h); !problem.empty()) return problem;
  return segments_problem(f, h);
}

}  // namespace fg::vk
