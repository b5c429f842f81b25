#pragma once
// Figures through gnuplot: a Figure is plain data (series of x/y points, axis
// labels with units); write_figure saves the data file and a self-contained
// gnuplot script beside the image, so a user can restyle any figure, then runs
// gnuplot for each requested terminal (svg, png via pngcairo, pdf via pdfcairo).
// Every text field (titles, axis labels, tic labels, per-point labels) is shown as
// written: it goes into the script as a single-quoted gnuplot string with the
// enhanced-text characters escaped, so text from the input can never run a command.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mix::io {

struct Series {
  std::string title;                  // legend entry; empty = no legend entry
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  // optional error bars / interval ends (x interval for xerrorbars)
  std::vector<std::string> labels;    // optional per-point text labels (style "labels")
  std::vector<double> z;              // cell values for style "heatmap" (x, y = cell centre)
  // gnuplot style: points, lines, linespoints, yerrorbars, xerrorbars, boxes,
  // labels, filledcurves (y_low..y_high band), heatmap (x, y, z: unit square cells
  // drawn as vectors, coloured through Figure::palette; a NaN z leaves the cell empty)
  std::string style = "linespoints";
  std::string color;                  // e.g. "#1f77b4"; empty = gnuplot default cycle
  int point_type = 7;
  double line_width = 1.5;
  std::string dash;                   // e.g. "2" for dashed
  std::string font;                   // labels: e.g. ",8", centred on the point (default: above it)
};

struct Figure {
  std::string title;
  std::string xlabel, ylabel;         // with units, e.g. "Gyrations, N", "%Gmm"
  bool logx = false, logy = false;
  std::optional<std::pair<double, double>> xrange, yrange;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> xtics;  // custom tic labels (categories)
  std::vector<std::pair<double, std::string>> ytics;
  std::string palette;                // e.g. "defined (-1 'blue', 0 'white', 1 'red')"
  std::optional<std::pair<double, double>> cbrange;
  // Raw gnuplot lines (arrows, markup labels, key position): written by the program,
  // never built from input text.
  std::vector<std::string> extra;
  std::string key = "top left";
  int width = 800, height = 560;
};

struct FigureFiles {
  std::filesystem::path script, data;
  std::vector<std::filesystem::path> images;
};

// Writes STEM.dat and STEM.gp and renders STEM.<ext> for each format ("svg",
// "png", "pdf"), each file whole or not at all (mix/io/output.hpp). Throws IoError
// when gnuplot is missing (before writing anything) or fails.
// The image formats of a comma list ("svg,png"): each svg, png or pdf (gnuplot's svg,
// pngcairo and pdfcairo terminals); throws InputError ("figure format 'x' is not ...") otherwise.
std::vector<std::string> figure_formats(const std::string& list);
FigureFiles write_figure(const Figure& fig, const std::filesystem::path& stem,
                         const std::vector<std::string>& formats = {"svg"});

// The gnuplot script text for a figure whose data file is `data_name`.
std::string gnuplot_script(const Figure& fig, const std::string& data_name,
                           const std::string& default_output);

bool gnuplot_available();
// Throws IoError "WHAT: gnuplot not found on PATH (install the Debian package
// gnuplot-nox)" when gnuplot is missing: for a figure the user asked for.
void require_gnuplot(const std::string& what);

}  // namespace mix::io
