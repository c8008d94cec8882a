# io: PNG and OpenEXR files for captures, golden images and quality tests.
#
# stb and tinyexr are linked as Debian's compiled shared libraries (libstb-dev, libtinyexr-dev):
# no source here defines STB_IMAGE_IMPLEMENTATION, STB_IMAGE_WRITE_IMPLEMENTATION or
# TINYEXR_IMPLEMENTATION, so a library that embeds its own copy (tinygltf defines stb_image's
# implementation unless told not to) meets no duplicate definitions from us.
# libtinyexr.so is built against the system zlib (not miniz) and records libz.so.1 as its own
# dependency; fg_io makes no zlib calls, so nothing is linked for it here.
find_package(tinyexr CONFIG REQUIRED)
find_path(FG_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(FG_STB_LIBRARY stb REQUIRED)

add_library(fg_io
  convert.cpp
  detail/file.cpp
  detail/shape.cpp
  exr.cpp
  half.cpp
  png.cpp
  read.cpp
)
target_include_directories(fg_io PUBLIC ${FG_PUBLIC_INCLUDES})
target_include_directories(fg_io SYSTEM PRIVATE ${FG_STB_INCLUDE_DIR})
target_compile_options(fg_io PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_io PUBLIC fg_core PRIVATE tinyexr::tinyexr ${FG_STB_LIBRARY})
add_library(fg::io ALIAS fg_io)
