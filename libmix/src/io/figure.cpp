#include "mix/io/figure.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mix/error.hpp"

namespace mix::io {
namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    // Enhanced text would make "a_b" a subscript: write "a\\_b" for a literal '_'.
    if (c == '_') out += "\\\\";
    out += c;
  }
  return out + "\"";
}

// File names inside the script must stay literal.
std::string quote_path(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("NaN"); }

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

std::string gnuplot_script(const Figure& fig, const std::string& data_name,
                           const std::string& default_output) {
  std::ostringstream g;
  g << "# gnuplot script written by mixtool; data in " << data_name << "\n"
    << "# Render another format with: gnuplot -e \"outfile='name.png'\" this.gp\n"
    << "if (!exists(\"outfile\")) outfile = " << quote_path(default_output) << "\n"
    << "ext = outfile[strlen(outfile)-2:strlen(outfile)]\n"
    << "if (ext eq \"png\") {\n  set terminal pngcairo size " << fig.width << "," << fig.height
    << " enhanced font \"Sans,11\"\n"
    << "} else { if (ext eq \"pdf\") {\n  set terminal pdfcairo size " << fig.width / 100.0 << "in,"
    << fig.height / 100.0 << "in enhanced font \"Sans,9\"\n"
    << "} else {\n  set terminal svg size " << fig.width << "," << fig.height
    << " enhanced font \"Sans,12\" background \"white\"\n} }\n"
    << "set output outfile\n"
    << "set encoding utf8\n";
  if (!fig.title.empty()) g << "set title " << quote(fig.title) << "\n";
  g << "set xlabel " << quote(fig.xlabel) << "\nset ylabel " << quote(fig.ylabel) << "\n";
  g << "set grid lc rgb \"#dddddd\"\nset key " << fig.key << " box opaque\n";
  if (fig.logx) g << "set logscale x\nset format x \"10^{%L}\"\n";
  if (fig.logy) g << "set logscale y\n";
  if (fig.xrange) g << "set xrange [" << num(fig.xrange->first) << ":" << num(fig.xrange->second) << "]\n";
  if (fig.yrange) g << "set yrange [" << num(fig.yrange->first) << ":" << num(fig.yrange->second) << "]\n";
  if (!fig.xtics.empty()) {
    g << "set xtics (";
    for (std::size_t i = 0; i < fig.xtics.size(); ++i)
      g << (i ? ", " : "") << quote(fig.xtics[i].second) << " " << num(fig.xtics[i].first);
    g << ")\n";
  }
  if (!fig.ytics.empty()) {
    g << "set ytics (";
    for (std::size_t i = 0; i < fig.ytics.size(); ++i)
      g << (i ? ", " : "") << quote(fig.ytics[i].second) << " " << num(fig.ytics[i].first);
    g << ")\n";
  }
  if (!fig.palette.empty()) g << "set palette " << fig.palette << "\n";
  if (fig.cbrange) g << "set cbrange [" << num(fig.cbrange->first) << ":" << num(fig.cbrange->second) << "]\n";
  for (const auto& e : fig.extra) g << e << "\n";
  g << "plot ";
  for (std::size_t i = 0; i < fig.series.size(); ++i) {
    const Series& s = fig.series[i];
    if (i) g << ", \\\n     ";
    g << quote_path(data_name) << " index " << i << " ";
    std::string lc = s.color.empty() ? std::string() : " lc rgb " + quote(s.color);
    std::string dt = s.dash.empty() ? std::string() : " dt " + s.dash;
    std::string t = s.title.empty() ? std::string(" notitle") : " title " + quote(s.title);
    if (s.style == "yerrorbars") {
      g << "using 1:2:3:4 with yerrorbars pt " << s.point_type << lc << t;
    } else if (s.style == "xerrorbars") {
      g << "using 1:2:3:4 with xerrorbars pt " << s.point_type << lc << t;
    } else if (s.style == "filledcurves") {
      g << "using 1:3:4 with filledcurves fs transparent solid 0.2 noborder" << lc << t;
    } else if (s.style == "heatmap") {
      g << "using 1:2:6 with image" << t;
    } else if (s.style == "labels") {
      g << "using 1:2:5 with labels offset 0,0.8" << lc << t;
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
    throw InputError(fmt::format("--figure-format: '{}' is not svg, png or pdf", f));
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
  std::error_code ec;
  fs::create_directories(dir, ec);
  const std::string base = stem.filename().string();
  files.data = dir / (base + ".dat");
  files.script = dir / (base + ".gp");
  {
    std::ofstream d(files.data);
    if (!d) throw IoError(fmt::format("{}: cannot write figure data", files.data.string()));
    d << "# " << (fig.title.empty() ? base : fig.title) << "\n";
    for (std::size_t i = 0; i < fig.series.size(); ++i) {
      const Series& s = fig.series[i];
      if (i) d << "\n\n";
      d << "# series " << i << ": " << s.title << "\n# x y y_low y_high label z\n";
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        double lo = k < s.y_low.size() ? s.y_low[k] : NAN;
        double hi = k < s.y_high.size() ? s.y_high[k] : NAN;
        std::string label = k < s.labels.size() ? quote(s.labels[k]) : std::string("\"\"");
        d << num(s.x[k]) << ' ' << num(k < s.y.size() ? s.y[k] : NAN) << ' ' << num(lo) << ' '
          << num(hi) << ' ' << label << ' ' << num(k < s.z.size() ? s.z[k] : NAN) << "\n";
      }
      if (s.x.empty()) d << "NaN NaN NaN NaN \"\" NaN\n";
    }
  }
  const std::string default_ext = formats.empty() ? "svg" : formats.front();
  {
    std::ofstream g(files.script);
    if (!g) throw IoError(fmt::format("{}: cannot write gnuplot script", files.script.string()));
    g << gnuplot_script(fig, base + ".dat", base + "." + default_ext);
  }
  if (!gnuplot_available())
    throw IoError("gnuplot not found on PATH (install the Debian package gnuplot-nox)");
  for (const auto& ext : formats) {
    fs::path image = dir / (base + "." + ext);
    int rc = run_gnuplot(dir, {"-e", "outfile='" + base + "." + ext + "'", base + ".gp"});
    if (rc != 0 || !fs::exists(image))
      throw IoError(fmt::format("gnuplot failed (exit {}) drawing {}", rc, image.string()));
    files.images.push_back(image);
  }
  return files;
}

}  // namespace mix::io
