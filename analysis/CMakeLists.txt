# statistics, Welch PSD (FFTW), ISO 2631-1 weighting and comfort metrics
add_library(seatbench_analysis STATIC
  biquad.cpp
  inference.cpp
  iso2631.cpp
  statistics.cpp
  welch_psd.cpp
)
add_library(seatbench::analysis ALIAS seatbench_analysis)
target_link_libraries(seatbench_analysis
  PUBLIC seatbench_root
  PRIVATE PkgConfig::FFTW3 seatbench_warnings
)
