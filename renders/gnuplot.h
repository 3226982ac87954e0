// The one way to gnuplot: a script in, a PNG out (written under PNG.tmp,
// renamed when gnuplot exits cleanly). Whatever gnuplot says is caught, never
// printed: a warning or an error is a RenderError naming the PNG and quoting
// gnuplot, and no PNG is left. Our scripts are written to draw without a warning
// (a constant metric is not plotted at all, plots.h), so one that warns is a defect to hear of.
#pragma once

#include <string>

namespace crane::renders {

bool GnuplotAvailable();
// Throws RenderError naming the package to install.
void RequireGnuplot();

// Runs `script` (with `set output` prepended) and writes `png`. Throws RenderError.
void Gnuplot(const std::string& script, const std::string& png);

// A gnuplot single-quoted string's text: a quote is doubled.
std::string Quoted(std::string s);

}  // namespace crane::renders
