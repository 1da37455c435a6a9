#pragma once
// Where an identified damper model fails, in figures a person can read (identify's report):
// the chosen model's residual (measured − model force) as force–velocity loops measured vs
// model at three command levels (the 5th and 95th percentile of the data's command and the
// median of the commands between them),
// its Welch PSD beside the measured force's, and its mean and RMS against velocity and against
// command. The data go to residuals/*.csv, the figure to residuals.png (the project's one
// gnuplot style); without gnuplot the data and the report are still written.
#include <map>
#include <ostream>
#include <string>

#include "bench/studies/identify.hpp"

namespace seatbench::bench {

struct ResidualFigures {
  std::map<std::string, std::string> files;  // "residuals/….csv", and "residuals.png" when drawn
  std::string markdown;                      // a section of report.md
};

// the CSV files (each with a header line):
//   residuals/loops_by_command.csv  level,command_v,velocity_m_per_s,force_measured_n,force_model_n,residual_n
//   residuals/psd.csv               frequency_hz,residual_psd_n2_per_hz,measured_psd_n2_per_hz
//   residuals/vs_velocity.csv       velocity_m_per_s,samples,residual_mean_n,residual_rms_n
//   residuals/vs_command.csv        command_v,samples,residual_mean_n,residual_rms_n
// `gnuplot_log`: where a missing figure is said
ResidualFigures RenderResidualFigures(const IdentifyStudy& s, std::ostream* gnuplot_log = nullptr);

}  // namespace seatbench::bench
