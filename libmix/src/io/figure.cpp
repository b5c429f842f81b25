#include "mix/io/figure.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace mix::io {
namespace {

// Every string written into a script is a single-quoted gnuplot string: gnuplot does
// no backquote (shell) substitution, macro expansion or escape processing inside it, so
// a label from the input cannot run a command. A literal ' is concatenated in as "'"
// (gnuplot 5.4 reads a string opening with '' as the empty string).
void single_quoted(std::string& out, char c) {
  if (c == '\'') out += "'.\"'\".'";
  else out += c;
}

// Text shown as written. A line break (LF, CR LF or CR) stays one; a tab stays; other
// control characters are shown as \xHH.
std::string shown(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (s[i] == '\r') {
      if (i + 1 < s.size() && s[i + 1] == '\n') continue;  // CR LF: one line break
      out += '\n';
    } else if (s[i] != '\n' && s[i] != '\t' && (u < 0x20 || u == 0x7f)) {
      out += fmt::format("\\x{:02X}", u);
    } else {
      out += s[i];
    }
  }
  return out;
}

// The quoted string; a line break is concatenated in as "\n" (a double-quoted piece
// holding only that escape). The terminals are enhanced (the program's own markup, e.g.
// the 10^{%L} log tics, needs it), so with `escape` enhanced text's \ ^ _ @ ~ { } are
// written with a backslash and shown as written.
std::string text(const std::string& s, bool escape) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\n') {
      out += "'.\"\\n\".'";
      continue;
    }
    if (escape && std::string_view("\\^_@~{}").find(c) != std::string_view::npos) out += '\\';
    single_quoted(out, c);
  }
  return out + "'";
}

// An escaped & leaves a raw & in the SVG (then not XML): a text holding one is drawn
// noenhanced instead, unescaped.
bool needs_noenhanced(const std::string& s) { return s.find('&') != std::string::npos; }

// A title, axis label or per-point label shown as written.
std::string label(const std::string& s) {
  const std::string t = shown(s);
  return needs_noenhanced(t) ? text(t, false) + " noenhanced" : text(t, true);
}

// A file name: literal (no enhanced-text escapes). A control character cannot be made
// inert on gnuplot's one-line commands and is refused.
std::string path_text(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw IoError(fmt::format("{}: a figure file name must not contain control characters", printable(s)));
    single_quoted(out, c);
  }
  return out + "'";
}

// The label column of the data file (for reading; the figure takes its text from the
// script): one field in double quotes, so quotes and control characters are replaced.
std::string data_label(const std::string& s) {
  std::string out = "\"";
  for (char c : printable(s)) out += c == '"' ? '\'' : c;
  return out + "\"";
}

// A comment line of the script or data file: control characters shown as \xHH so
// that the text stays on its line.
std::string comment_text(const std::string& s) { return printable(s); }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("NaN"); }

// set xtics ("label" position, ...): noenhanced for the axis when any label needs it.
void tics(std::ostream& g, const char* axis, const std::vector<std::pair<double, std::string>>& list) {
  if (list.empty()) return;
  const bool literal = std::any_of(list.begin(), list.end(),
                                  [](const auto& tic) { return needs_noenhanced(shown(tic.second)); });
  g << "set " << axis << " (";
  for (std::size_t i = 0; i < list.size(); ++i) {
    // A tic label is a format for the tic's value: a literal % is written %%.
    std::string t;
    for (char c : shown(list[i].second)) t += c == '%' ? std::string("%%") : std::string(1, c);
    g << (i ? ", " : "") << text(t, !literal) << " " << num(list[i].first);
  }
  g << ")" << (literal ? " noenhanced" : "") << "\n";
}

// Runs gnuplot in `dir` with the given arguments; returns its exit status.
int run_gnuplot(const std::filesystem::path& dir, const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>("gnuplot"));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp("gnuplot", argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool gnuplot_available() {
  static const bool found = [] {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "/usr/bin");
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty() && access((std::filesystem::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
    return false;
  }();
  return found;
}

void require_gnuplot(const std::string& what) {
  if (!gnuplot_available())
    throw IoError(fmt::format("{}: gnuplot not found on PATH (install the Debian package gnuplot-nox)", what));
}

std::string gnuplot_script(const Figure& fig, const std::string& data_name,
                           const std::string& default_output) {
  std::ostringstream g;
  g << "# gnuplot script written by mixtool; data in " << comment_text(data_name) << "\n"
    << "# Render another format with: gnuplot -e \"outfile='name.png'\" this.gp\n"
    << "if (!exists(\"outfile\")) outfile = " << path_text(default_output) << "\n"
    << "ext = outfile[strlen(outfile)-2:strlen(outfile)]\n"
    << "if (ext eq \"png\") {\n  set terminal pngcairo size " << fig.width << "," << fig.height
    << " enhanced font \"Sans,11\"\n"
    << "} else { if (ext eq \"pdf\") {\n  set terminal pdfcairo size " << fig.width / 100.0 << "in,"
    << fig.height / 100.0 << "in enhanced font \"Sans,9\"\n"
    << "} else {\n  set terminal svg size " << fig.width << "," << fig.height
    << " enhanced font \"Sans,12\" background \"white\"\n} }\n"
    << "set output outfile\n"
    << "set encoding utf8\n";
  if (!fig.title.empty()) g << "set title " << label(fig.title) << "\n";
  g << "set xlabel " << label(fig.xlabel) << "\nset ylabel " << label(fig.ylabel) << "\n";
  // "width 2": the browser's font is wider than gnuplot's estimate of it (a long title
  // ran over the key's box).
  g << "set grid lc rgb \"#dddddd\"\nset key " << fig.key << " box opaque width 2\n";
  if (fig.logx) {
    // Plain tic numbers (1, 10, 100) over a few decades, powers of ten beyond.
    double lo = INFINITY, hi = 0;
    for (const Series& s : fig.series)
      for (double x : s.x)
        if (std::isfinite(x) && x > 0) lo = std::min(lo, x), hi = std::max(hi, x);
    if (fig.xrange) lo = fig.xrange->first, hi = fig.xrange->second;
    const bool plain = lo >= 1e-3 && hi <= 1e5;
    g << "set logscale x\nset format x \"" << (plain ? "%g" : "10^{%L}") << "\"\n";
  }
  if (fig.logy) g << "set logscale y\n";
  if (fig.xrange) g << "set xrange [" << num(fig.xrange->first) << ":" << num(fig.xrange->second) << "]\n";
  if (fig.yrange) g << "set yrange [" << num(fig.yrange->first) << ":" << num(fig.yrange->second) << "]\n";
  tics(g, "xtics", fig.xtics);
  tics(g, "ytics", fig.ytics);
  if (!fig.palette.empty()) g << "set palette " << fig.palette << "\n";
  if (fig.cbrange) g << "set cbrange [" << num(fig.cbrange->first) << ":" << num(fig.cbrange->second) << "]\n";
  for (const auto& e : fig.extra) g << e << "\n";
  // Per-point text as labels of the script (a string read from the data file by
  // "with labels" goes through gnuplot's escape processing and cannot hold a quote).
  for (const Series& s : fig.series) {
    if (s.style != "labels") continue;
    for (std::size_t k = 0; k < s.labels.size() && k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      g << "set label " << label(s.labels[k]) << " at " << num(s.x[k]) << "," << num(s.y[k])
        << (s.font.empty() ? " center offset 0,0.8 front" : " center font " + text(s.font, false) + " front") << (s.color.empty() ? std::string() : " tc rgb " + text(s.color, false)) << "\n";
    }
  }
  g << "plot ";
  for (std::size_t i = 0; i < fig.series.size(); ++i) {
    const Series& s = fig.series[i];
    if (i) g << ", \\\n     ";
    g << path_text(data_name) << " index " << i << " ";
    std::string lc = s.color.empty() ? std::string() : " lc rgb " + text(s.color, false);
    std::string dt = s.dash.empty() ? std::string() : " dt " + s.dash;
    std::string t = s.title.empty() ? std::string(" notitle") : " title " + label(s.title);
    if (s.style == "yerrorbars") {
      g << "using 1:2:3:4 with yerrorbars pt " << s.point_type << lc << t;
    } else if (s.style == "xerrorbars") {
      g << "using 1:2:3:4 with xerrorbars pt " << s.point_type << lc << t;
    } else if (s.style == "filledcurves") {
      g << "using 1:3:4 with filledcurves fs transparent solid 0.2 noborder" << lc << t;
    } else if (s.style == "heatmap") {
      // Vector cells of side 1 centred on (x, y), coloured by z (NaN cells are not drawn).
      g << "using 1:2:(0.5):(0.5):6 with boxxyerror fs solid 1.0 border lc rgb \"#ffffff\" fc palette" << t;
    } else if (s.style == "labels") {
      g << "using 1:2 with points ps 0" << t;  // the text is in the labels above
    } else if (s.style == "boxes") {
      g << "using 1:2 with boxes fs solid 0.6 border lc rgb \"#333333\"" << lc << t;
    } else if (s.style == "points") {
      g << "using 1:2 with points pt " << s.point_type << " ps 1.1" << lc << t;
    } else if (s.style == "lines") {
      g << "using 1:2 with lines lw " << s.line_width << dt << lc << t;
    } else {
      g << "using 1:2 with linespoints lw " << s.line_width << " pt " << s.point_type << dt << lc << t;
    }
  }
  g << "\n";
  return g.str();
}

namespace {
void check_format(const std::string& f) {
  if (f != "svg" && f != "png" && f != "pdf")
    throw InputError(fmt::format("figure format '{}' is not svg, png or pdf", f));
}
}  // namespace

std::vector<std::string> figure_formats(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    std::string f = list.substr(start, end - start);
    f.erase(0, f.find_first_not_of(' '));
    f.erase(f.find_last_not_of(' ') + 1);
    check_format(f);
    out.push_back(f);
    start = end + 1;
  }
  return out;
}

FigureFiles write_figure(const Figure& fig, const std::filesystem::path& stem,
                         const std::vector<std::string>& formats) {
  namespace fs = std::filesystem;
  for (const auto& f : formats) check_format(f);
  FigureFiles files;
  fs::path dir = stem.parent_path().empty() ? fs::path(".") : stem.parent_path();
  const std::string base = stem.filename().string();
  path_text(base);  // a name that cannot go into the script is refused before writing anything
  require_gnuplot(printable((dir / (base + "." + (formats.empty() ? "svg" : formats.front()))).string()));
  std::error_code ec;
  fs::create_directories(dir, ec);
  files.data = dir / (base + ".dat");
  files.script = dir / (base + ".gp");
  write_file(files.data, [&](std::ostream& d) {
    d << "# " << comment_text(fig.title.empty() ? base : fig.title) << "\n";
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
      const Series& s = fig.series[i];
      if (i) d << "\n\n";
      d << "# series " << i << ": " << comment_text(s.title) << "\n# x y y_low y_high label z\n";
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        double lo = k < s.y_low.size() ? s.y_low[k] : NAN;
        double hi = k < s.y_high.size() ? s.y_high[k] : NAN;
        std::string cell = k < s.labels.size() ? data_label(s.labels[k]) : std::string("\"\"");
        d << num(s.x[k]) << ' ' << num(k < s.y.size() ? s.y[k] : NAN) << ' ' << num(lo) << ' '
          << num(hi) << ' ' << cell << ' ' << num(k < s.z.size() ? s.z[k] : NAN) << "\n";
      }
      if (s.x.empty()) d << "NaN NaN NaN NaN \"\" NaN\n";
    }
  });
  const std::string default_ext = formats.empty() ? "svg" : formats.front();
  write_file(files.script, gnuplot_script(fig, base + ".dat", base + "." + default_ext));
  for (const auto& ext : formats) {
    // gnuplot draws into a temporary beside the image, renamed into place when complete.
    const fs::path image = dir / (base + "." + ext);
    const fs::path drawn = temporary_beside(image);
    const int rc = run_gnuplot(dir, {"-e", "outfile = " + path_text(drawn.filename().string()), base + ".gp"});
    std::error_code size_ec;
    if (rc != 0 || fs::file_size(drawn, size_ec) == 0 || size_ec) {
      fs::remove(drawn, size_ec);
      throw IoError(fmt::format("gnuplot failed (exit {}) drawing {}", rc, printable(image.string())));
    }
    replace_with(drawn, image);
    files.images.push_back(image);
  }
  return files;
}

}  // namespace mix::io
