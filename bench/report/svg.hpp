#pragma once
// gnuplot's SVG made fit to embed in report.html: smaller, drawn the same, as a data URI.
#include <string>

namespace seatbench::bench {

// gnuplot's SVG, smaller and drawn the same: no indentation, titles or empty groups, path
// coordinates to 0.1 px, and each distinct attribute set of its style groups
// (<g fill=… stroke-linecap=…>) one CSS class
std::string MinifySvg(const std::string& svg);

// an SVG as a data URI: percent-encoded where a URI or the HTML attribute needs it
std::string SvgDataUri(const std::string& svg);

}  // namespace seatbench::bench
