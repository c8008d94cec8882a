// Linked into the image fuzzer only: stb_image and tinyexr compiled from their headers here, with
// the fuzzer's coverage instrumentation and the sanitizers, so the target explores and checks
// the decoders themselves. Every other build uses Debian's compiled shared libraries (see
// framegraph/io/CMakeLists.txt), which the fuzzer can neither see into nor check; the linker
// takes these definitions before the shared libraries'.
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#define TINYEXR_IMPLEMENTATION
#include <tinyexr.h>
