#pragma once
// Figures as PNG through gnuplot (Debian's gnuplot-nox, cairo terminal): imd writes the data
// and a short script, gnuplot draws. Plotting is gnuplot's trade, and its PNGs look right
// without a plotting library linked in.

#include <string>

namespace imd {

// Runs `script` (which must plot to the file named by the variable `out`) and leaves the PNG
// at `png_path`, written under a temporary name and renamed. Throws std::runtime_error with
// gnuplot's message when it is missing or fails.
void render_gnuplot_png(const std::string& script, const std::string& png_path);

}  // namespace imd
