// mixtool gradation FILE: NMAS/NMPS, M 323 control points, the 0.45-power maximum
// density line, Bailey ratios, fineness modulus, surface area (and film thickness),
// and a 0.45-power gradation chart through gnuplot.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/figure.hpp"
#include "mix/io/gradation_table.hpp"

namespace mixtool {
namespace {

namespace gr = mix::gradation;
using mix::io::Cell;

struct Options {
  InputOptions in;
  OutputOptions out;
  std::string group;
  std::optional<double> nmas, nmps, pbe, pb, gb;
  std::string figure;
  std::string figure_formats = "svg";
};

std::string size_text(double d) { return fmt::format("{:g}", d); }

using Analysis = gr::Summary;

nlohmann::json opt_json(const std::optional<double>& v) { return v ? mix::io::json_number(*v) : nlohmann::json(); }

// The sieves and reference lines the table and the chart share.
struct Layout {
  std::optional<double> mdl_size;       // maximum size of the maximum density line
  double control_nmas = 0.0;            // NMAS of the control points shown; 0: none
  std::vector<gr::ControlPoint> points;
  std::vector<double> sieves;           // union of the gradations' and control points' sieves, largest first
};

Layout layout(const std::vector<Analysis>& all, const Options& o) {
  Layout l;
  // Maximum size for the maximum density line: from --nmas, else the first gradation.
  if (o.nmas) l.mdl_size = gr::next_larger_sieve(*o.nmas);
  else if (all.front().maximum_size_mm) l.mdl_size = all.front().maximum_size_mm;
  l.control_nmas = all.front().control_nmas_mm;
  if (l.control_nmas > 0.0) l.points = gr::control_points(l.control_nmas);
  auto add = [&](double d) {
    if (std::none_of(l.sieves.begin(), l.sieves.end(), [&](double s) { return gr::same_sieve(s, d); }))
      l.sieves.push_back(d);
  };
  for (const auto& a : all)
    for (double d : a.gradation.size_mm) add(d);
  for (const auto& p : l.points) add(p.size_mm);
  std::sort(l.sieves.begin(), l.sieves.end(), std::greater<>());
  return l;
}

// % passing per sieve, one column per gradation, with the reference lines.
mix::io::TextTable gradation_table(const std::vector<Analysis>& all, const Layout& l, const std::string& source) {
  mix::io::TextTable gt;
  gt.title = fmt::format("Gradation, % passing ({})", source);
  gt.id = "gradation";
  gt.header = {"Sieve", "Size, mm"};
  for (const auto& a : all) gt.header.push_back(a.gradation.name + ", %");
  if (l.mdl_size) gt.header.push_back(fmt::format("Max density line (D = {:g} mm), %", *l.mdl_size));
  if (!l.points.empty()) {
    gt.header.push_back(fmt::format("Control min ({:g} mm NMAS), %", l.control_nmas));
    gt.header.push_back("Control max, %");
  }
  for (double d : l.sieves) {
    std::vector<Cell> row{Cell(gr::sieve_label(d)), Cell::sig(d, 4)};
    row[1].text = size_text(d);
    for (const auto& a : all) {
      auto it = std::find_if(a.gradation.size_mm.begin(), a.gradation.size_mm.end(), [&](double s) { return gr::same_sieve(s, d); });
      row.push_back(it == a.gradation.size_mm.end()
                        ? Cell("-")
                        : Cell::fixed(a.gradation.percent_passing[static_cast<std::size_t>(it - a.gradation.size_mm.begin())], 1));
    }
    if (l.mdl_size) row.push_back(Cell::fixed(gr::max_density_passing(d, *l.mdl_size), 1));
    if (!l.points.empty()) {
      auto it = std::find_if(l.points.begin(), l.points.end(), [&](const gr::ControlPoint& p) { return gr::same_sieve(p.size_mm, d); });
      if (it == l.points.end()) {
        row.push_back(Cell(""));
        row.push_back(Cell(""));
      } else {
        row.push_back(it->min_pct ? Cell::fixed(*it->min_pct, 0) : Cell(""));
        row.push_back(it->max_pct ? Cell::fixed(*it->max_pct, 0) : Cell(""));
      }
    }
    gt.rows.push_back(std::move(row));
  }
  return gt;
}

// The properties, one column per gradation, with the notes.
mix::io::TextTable properties_table(const std::vector<Analysis>& all, const Options& o) {
  mix::io::TextTable pt;
  pt.title = "Gradation properties";
  pt.id = "gradation_properties";
  pt.header = {"Property"};
  for (const auto& a : all) pt.header.push_back(a.gradation.name);
  auto prop = [&](const std::string& label, const std::function<Cell(const Analysis&)>& f) {
    std::vector<Cell> row{Cell(label)};
    for (const auto& a : all) row.push_back(f(a));
    pt.rows.push_back(std::move(row));
  };
  auto opt_cell = [](const std::optional<double>& v, int dec) { return v ? Cell::fixed(*v, dec) : Cell("-"); };
  auto size_cell = [](const std::optional<double>& v) {
    if (!v) return Cell("-");
    Cell c = Cell::sig(*v, 4);
    c.text = size_text(*v);
    return c;
  };
  prop("NMAS (Superpave), mm", [&](const Analysis& a) { return size_cell(a.nmas_mm); });
  prop("Maximum size (Superpave), mm", [&](const Analysis& a) { return size_cell(a.maximum_size_mm); });
  prop("NMPS (Bailey), mm", [&](const Analysis& a) { return size_cell(a.nmps_mm); });
  prop("Control points (M 323)", [&](const Analysis& a) {
    if (a.control.empty()) return Cell("-");
    std::string failed, unlisted;
    for (const auto& c : a.control) {
      if (!c.passing) unlisted += (unlisted.empty() ? "" : " ") + size_text(c.point.size_mm);
      else if (!c.pass) failed += (failed.empty() ? "" : " ") + size_text(c.point.size_mm);
    }
    std::string text = failed.empty() ? fmt::format("pass ({:g} mm)", a.control_nmas_mm)
                                      : fmt::format("FAIL at {} mm ({:g} mm NMAS)", failed, a.control_nmas_mm);
    if (!unlisted.empty()) text += "; not listed: " + unlisted + " mm";
    return Cell(text);
  });
  prop("Bailey CA ratio", [&](const Analysis& a) { return a.bailey ? Cell::fixed(a.bailey->ca_ratio, 2) : Cell("-"); });
  prop("Bailey FAc ratio", [&](const Analysis& a) { return a.bailey ? Cell::fixed(a.bailey->fac_ratio, 2) : Cell("-"); });
  prop("Bailey FAf ratio", [&](const Analysis& a) { return a.bailey ? Cell::fixed(a.bailey->faf_ratio, 2) : Cell("-"); });
  prop("Bailey HS/PCS/SCS/TCS, mm", [&](const Analysis& a) {
    return a.bailey ? Cell(fmt::format("{:g}/{:g}/{:g}/{:g}", a.bailey->half_sieve_mm, a.bailey->pcs_mm,
                                       a.bailey->scs_mm, a.bailey->tcs_mm))
                    : Cell("-");
  });
  prop("Fineness modulus", [&](const Analysis& a) { return opt_cell(a.fineness_modulus, 2); });
  prop("Surface area, m2/kg", [&](const Analysis& a) { return opt_cell(a.surface_area_m2_per_kg, 2); });
  prop("P0.075, %", [&](const Analysis& a) { return opt_cell(gr::passing_at(a.gradation, 0.075), 1); });
  if (o.pbe) prop("Film thickness, um", [&](const Analysis& a) { return opt_cell(a.film_thickness_um, 1); });
  for (const auto& a : all)
    for (const auto& n : a.notes) pt.notes.push_back(n);
  return pt;
}

// The 0.45-power chart (--figure): the note on the document and its JSON.
nlohmann::json write_chart(const std::vector<Analysis>& all, const Layout& l, const Options& o, mix::io::Document& doc) {
  mix::io::Figure fig;
  fig.title = "Gradation chart (0.45 power)";
  // The label carries enhanced-text markup (a superscript), so it is a raw line.
  fig.extra.push_back("set xlabel 'Sieve size, mm (axis scaled to size^{0.45})'");
  fig.ylabel = "Percent passing, %";
  fig.yrange = std::pair{0.0, 100.0};
  const double top = l.mdl_size ? *l.mdl_size : l.sieves.front();
  fig.xrange = std::pair{0.0, std::pow(std::max(top, l.sieves.front()), 0.45) * 1.03};
  for (double d : l.sieves) fig.xtics.emplace_back(std::pow(d, 0.45), size_text(d));
  fig.extra.push_back("set xtics rotate by -60");
  fig.key = "bottom right";
  if (l.mdl_size) {
    mix::io::Series s;
    s.title = fmt::format("Maximum density line (D = {:g} mm)", *l.mdl_size);
    s.style = "lines";
    s.dash = "2";
    s.color = "#555555";
    s.x = {0.0, std::pow(*l.mdl_size, 0.45)};
    s.y = {0.0, 100.0};
    fig.series.push_back(std::move(s));
  }
  if (!l.points.empty()) {
    // Two-sided bands as bars; single limits (100, "90 max") as marks.
    mix::io::Series bands, marks;
    bands.title = fmt::format("M 323 control points ({:g} mm NMAS)", l.control_nmas);
    bands.style = "yerrorbars";
    bands.color = marks.color = "#d62728";
    bands.point_type = 0;
    marks.style = "points";
    marks.point_type = 2;
    for (const auto& p : l.points) {
      const double x = std::pow(p.size_mm, 0.45);
      if (p.min_pct && p.max_pct && *p.min_pct < *p.max_pct) {
        bands.x.push_back(x);
        bands.y.push_back(0.5 * (*p.min_pct + *p.max_pct));
        bands.y_low.push_back(*p.min_pct);
        bands.y_high.push_back(*p.max_pct);
      } else {
        marks.x.push_back(x);
        marks.y.push_back(p.max_pct ? *p.max_pct : *p.min_pct);
      }
    }
    fig.series.push_back(std::move(bands));
    fig.series.push_back(std::move(marks));
  }
  for (const auto& a : all) {
    mix::io::Series s;
    s.title = a.gradation.name;
    for (std::size_t i = 0; i < a.gradation.size_mm.size(); ++i) {
      s.x.push_back(std::pow(a.gradation.size_mm[i], 0.45));
      s.y.push_back(a.gradation.percent_passing[i]);
    }
    fig.series.push_back(std::move(s));
  }
  std::filesystem::path stem(o.figure);
  if (stem.has_extension()) stem.replace_extension();
  const auto files = mix::io::write_figure(fig, stem, mix::io::figure_formats(o.figure_formats));
  doc.notes.push_back(fmt::format("Figure: {} (gnuplot script {}, data {})",
                                  files.images.empty() ? std::string("-") : files.images.front().string(),
                                  files.script.string(), files.data.string()));
  nlohmann::json images = nlohmann::json::array();
  for (const auto& p : files.images) images.push_back(p.string());
  return {{"images", images}, {"script", files.script.string()}, {"data", files.data.string()}};
}

nlohmann::json gradations_json(const std::vector<Analysis>& all, const Layout& l) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& a : all) {
    nlohmann::json cps = nlohmann::json::array();
    for (const auto& c : a.control)
      cps.push_back({{"size_mm", c.point.size_mm},
                     {"min_pct", opt_json(c.point.min_pct)},
                     {"max_pct", opt_json(c.point.max_pct)},
                     {"passing_pct", opt_json(c.passing)},
                     {"pass", c.passing ? nlohmann::json(c.pass) : nlohmann::json()}});
    nlohmann::json mdl = nlohmann::json::array();
    for (double d : a.gradation.size_mm) mdl.push_back(l.mdl_size ? mix::io::json_number(gr::max_density_passing(d, *l.mdl_size))
                                                        : nlohmann::json());
    nlohmann::json bailey;
    if (a.bailey)
      bailey = {{"nmps_mm", a.bailey->nmps_mm},     {"half_sieve_mm", a.bailey->half_sieve_mm},
                {"pcs_mm", a.bailey->pcs_mm},       {"scs_mm", a.bailey->scs_mm},
                {"tcs_mm", a.bailey->tcs_mm},       {"ca_ratio", a.bailey->ca_ratio},
                {"fac_ratio", a.bailey->fac_ratio}, {"faf_ratio", a.bailey->faf_ratio}};
    const auto verdict = gr::control_points_pass(a.control);
    js.push_back({{"name", a.gradation.name},
                  {"sieves_mm", a.gradation.size_mm},
                  {"percent_passing", a.gradation.percent_passing},
                  {"nmas_mm", opt_json(a.nmas_mm)},
                  {"maximum_size_mm", opt_json(a.maximum_size_mm)},
                  {"nmps_mm", opt_json(a.nmps_mm)},
                  {"control_nmas_mm", a.control_nmas_mm > 0 ? nlohmann::json(a.control_nmas_mm) : nlohmann::json()},
                  {"control_points", cps},
                  {"control_points_pass", verdict ? nlohmann::json(*verdict) : nlohmann::json()},
                  {"max_density_line_pct", mdl},
                  {"bailey", bailey},
                  {"fineness_modulus", opt_json(a.fineness_modulus)},
                  {"surface_area_m2_per_kg", opt_json(a.surface_area_m2_per_kg)},
                  {"p0075_pct", opt_json(gr::passing_at(a.gradation, 0.075))},
                  {"film_thickness_um", opt_json(a.film_thickness_um)},
                  {"notes", a.notes}});
  }
  return js;
}

void run(const Options& o) {
  (void)mix::io::figure_formats(o.figure_formats);  // checked even when no figure is asked for
  if (!o.figure.empty()) mix::io::require_gnuplot("--figure");
  const std::string text = mix::io::read_file(o.in.file);
  const std::string source = o.in.file == "-" ? std::string("<stdin>") : o.in.file;
  const auto t = mix::io::read_csv(text, source, csv_options(o.in));
  const auto set = mix::io::gradations_from_table(t, o.group);
  gr::SummaryOptions so;
  so.nmas_mm = o.nmas;
  so.nmps_mm = o.nmps;
  so.pbe_pct = o.pbe;
  so.pb_pct = o.pb;
  so.gb = o.gb;
  const std::vector<Analysis> all = gr::summarize(set.gradations, so);
  const Layout l = layout(all, o);

  mix::io::Document doc;
  doc.tables.push_back(gradation_table(all, l, t.source));
  doc.tables.push_back(properties_table(all, o));
  const nlohmann::json fig_json = o.figure.empty() ? nlohmann::json() : write_chart(all, l, o, doc);
  doc.json = {{"command", "gradation"},
              {"source", t.source},
              {"max_density_size_mm", opt_json(l.mdl_size)},
              {"gradations", gradations_json(all, l)},
              {"figure", fig_json}};
  emit(doc, o.out);
}

}  // namespace

void register_gradation(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = add_table_command(
      app, "gradation",
      "NMAS/NMPS, M 323 control points, 0.45-power maximum density line, Bailey ratios, fineness modulus, surface "
      "area and film thickness of one or more gradations; optional 0.45-power chart (gnuplot)",
      o->in, o->out, [o] { run(*o); });
  cmd->add_option("--group", o->group, "Column naming the gradation of each row (default: stockpile, blend, ...)");
  cmd->add_option("--nmas", o->nmas, "NMAS, mm, for the control points and maximum density line (default: computed)");
  cmd->add_option("--nmps", o->nmps,
                  "NMPS, mm, for the Bailey control sieves (default: one sieve above the first to retain > 15 %)");
  cmd->add_option("--figure", o->figure, "Write the 0.45-power chart to this path (STEM.svg, STEM.gp, STEM.dat)");
  cmd->add_option("--figure-format", o->figure_formats, "Chart formats: svg, png, pdf (comma list)")
      ->capture_default_str();
  cmd->add_option("--pbe", o->pbe, "Effective binder content, % of mix, for the film thickness");
  cmd->add_option("--pb", o->pb, "Binder content, % of mix (Ps = 100 - Pb in the film thickness; default Pbe)");
  cmd->add_option("--gb", o->gb, "Binder specific gravity for the film thickness");
}

}  // namespace mixtool
