#pragma once
// The line charts are drawn by scripts/plot_figures.py with Debian's python3-matplotlib (scripts/setup
// installs it); `cubeswarm figures` runs the script through this.
#include <string>
#include <vector>

namespace cubeswarm::cli {

/// Runs `PYTHON scripts/plot_figures.py ARGUMENTS...` and returns the paths it wrote (the "written" list
/// it prints). PYTHON is $CUBESWARM_PYTHON, else the build's CUBESWARM_PYTHON (/usr/bin/python3). The
/// script's messages go to stderr. Throws std::runtime_error when the Python cannot be run or the script
/// fails (e.g. matplotlib missing: its message says to run scripts/setup); the script writes no file then.
std::vector<std::string> run_plot_script(const std::vector<std::string>& arguments);

}  // namespace cubeswarm::cli
