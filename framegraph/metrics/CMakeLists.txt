# metrics: image-quality numbers (PSNR, SSIM, LDR and HDR FLIP, temporal instability) for captures and tests.
add_library(fg_metrics
  flip.cpp
  hdr_flip.cpp
  metrics.cpp
  reflection_score.cpp
)
target_include_directories(fg_metrics PUBLIC ${FG_PUBLIC_INCLUDES})
target_compile_options(fg_metrics PRIVATE ${FG_WARNINGS})
target_link_libraries(fg_metrics PUBLIC fg_io fg_core)
add_library(fg::metrics ALIAS fg_metrics)
