#pragma once
// pilcfd-sim run --plots: renders PNG plots of the run folders with the
// project's plotting script (sim_server/tools/plot_runs.py), which the
// install puts under <prefix>/share/pilcfd/ and the build copies to the same
// place relative to the executable; pilcfd-sim finds it as
// <directory of its own executable>/../share/pilcfd/plot_runs.py.
//
// Plots are a report, not part of a run: when the script is missing or
// /usr/bin/python3 cannot import matplotlib and numpy, the runs stand and
// the plots are skipped with the reason.

#include <filesystem>
#include <string>
#include <vector>

namespace pilcfd::sim_app {

struct PlotOutcome {
  enum Kind { rendered, skipped, failed } kind = rendered;
  std::string detail;  // why skipped or failed
};

// Where this executable looks for the plotting script.
std::filesystem::path plot_script_path();

// Plots `runs` (run folders) into `out_dir`.
PlotOutcome render_plots(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& runs);

}  // namespace pilcfd::sim_app
