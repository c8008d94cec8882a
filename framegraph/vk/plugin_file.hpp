#pragma once
// What a plugin file must be before dlopen may touch it. dlopen maps a library's segments and runs
// its code: a truncated library faults with SIGBUS when a page past its end is touched, a FIFO
// blocks the open forever, and a library for another machine fails with a vague message. So the
// file is checked first: a regular file holding an ELF shared object of this program's class,
// byte order and machine, each program header's bytes inside the file.

#include <string>

namespace fg::vk {

/// Why `path` cannot be a plugin, as a sentence for a message naming the file; empty when it can
/// be handed to dlopen. Reads only the ELF header and the program headers.
std::string plugin_file_problem(const std::string& path);

}  // namespace fg::vk
