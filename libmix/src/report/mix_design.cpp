// Report section: mix design — the volumetrics of Tables 5.5, 5.6 and 5.11 with
// the criteria checks, and the Rep. SP5 blend of Tables 5.7-5.9 against Indiana's
// SP5 gradation on a 0.45-power chart, beside the optimiser's blend.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mix/blend.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/gradation_table.hpp"
#include "mix/io/volumetrics_table.hpp"
#include "mix/volumetrics.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;
namespace vol = mix::volumetrics;
namespace gr = mix::gradation;

struct VolumetricsFile {
  const char* file;
  const char* label;
  const char* report_table;
  double nmas_mm;      // Table 5.12
  const char* source;  // rows analysed
};

void volumetrics_block(SectionWriter& w, const VolumetricsFile& vf, std::optional<double> p0075) {
  const auto t = w.dataset(vf.file);
  const auto columns = io::specimen_columns(t);
  std::vector<vol::Volumetrics> results;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.column("source").text(r) != vf.source) continue;
    // Gmm, Gmb, Gb, Pb, Gsb, and the printed derived values, which are checked against
    // what their inputs give.
    vol::SpecimenInput in = io::specimen_input(t, columns, r);
    in.name = t.column("specimen").text(r);
    in.p0075_pct = p0075;
    results.push_back(vol::analyse(in));
  }
  io::TextTable tab;
  tab.title = fmt::format("{} volumetrics (report Table {}): computed from Gmm, Gmb, Gb, Pb, Gsb; printed value in brackets where it differs",
                          vf.label, vf.report_table);
  tab.header = {"Property"};
  for (const auto& v : results) tab.header.push_back(v.name);
  struct Row {
    const char* name;
    vol::Quantity vol::Volumetrics::*q;
    int decimals;
    const char* field;
  };
  const std::vector<Row> rows = {
      {"Ps, %", &vol::Volumetrics::ps_pct, 1, "ps_pct"},       {"Gse", &vol::Volumetrics::gse, 3, "gse"},
      {"Pba, %", &vol::Volumetrics::pba_pct, 2, "pba_pct"},    {"Pbe, %", &vol::Volumetrics::pbe_pct, 2, "pbe_pct"},
      {"VTM (Va), %", &vol::Volumetrics::va_pct, 2, "va_pct"}, {"VMA, %", &vol::Volumetrics::vma_pct, 2, "vma_pct"},
      {"VFA, %", &vol::Volumetrics::vfa_pct, 2, "vfa_pct"},    {"%Gmm", &vol::Volumetrics::percent_gmm, 2, ""},
  };
  for (const auto& row : rows) {
    std::vector<Cell> c{row.name};
    for (const auto& v : results) {
      const auto& q = v.*row.q;
      std::string text = q.known() ? fmt::format("{:.{}f}", q.value, row.decimals) : std::string("-");
      for (const auto& d : v.discrepancies)
        if (d.field == row.field)
          text = fmt::format("{:.{}f} ({:.{}f})", d.computed, row.decimals, d.given, row.decimals);
      c.push_back(text);
    }
    tab.rows.push_back(c);
  }
  for (const auto& v : results)
    for (const auto& d : v.discrepancies)
      tab.notes.push_back(fmt::format("{}: printed {} = {:g} but its inputs give {:.4g} ({}).", v.name, d.field,
                                      d.given, d.computed, d.basis));
  const std::string id = std::string("volumetrics_") + vf.file;
  w.table(tab, id.substr(0, id.size() - 4));
  // Criteria: VMA minimum for the NMAS, VFA for 3-10 million ESALs, dust proportion.
  io::TextTable crit;
  crit.title = fmt::format("{}: Superpave volumetric criteria (NMAS {:g} mm, 3-10 million ESALs)", vf.label, vf.nmas_mm);
  crit.header = {"Specimen", "Criterion", "Value", "Minimum", "Maximum", "Pass"};
  std::vector<std::string> failing;
  for (const auto& v : results) {
    bool all = true;
    for (const auto& c : vol::check_criteria(v, vf.nmas_mm, 10.0)) {
      crit.rows.push_back({v.name, c.name, Cell::fixed(c.value, 2), c.min ? Cell::fixed(*c.min, 1) : Cell("-"),
                           c.max ? Cell::fixed(*c.max, 1) : Cell("-"), c.pass ? "pass" : "FAIL"});
      if (!c.pass) {
        if (all) failing.push_back(v.name + " (" + c.name);
        else failing.back() += ", " + c.name;
        all = false;
      }
    }
    if (!all) failing.back() += ")";
  }
  w.finding(fmt::format("{}: {} of {} specimens meet the M 323 volumetric criteria{}", vf.label,
                        results.size() - failing.size(), results.size(),
                        failing.empty() ? "" : fmt::format("; failing: {}", fmt::join(failing, "; "))));
  w.table(crit, id.substr(0, id.size() - 4) + "_criteria");
}

double x045(double d) { return std::pow(d, 0.45); }

io::Series gradation_series(const gr::Gradation& g, const std::string& title, const char* color, int pt) {
  io::Series s;
  s.title = title;
  s.color = color;
  s.point_type = pt;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i) {
    s.x.push_back(x045(g.size_mm[i]));
    s.y.push_back(g.percent_passing[i]);
  }
  return s;
}

}  // namespace

Cell sieve_size_cell(double size_mm) {
  Cell c = Cell::sig(size_mm, 4);
  c.text = fmt::format("{:g}", size_mm);
  return c;
}

// Tick marks at the sieves, labelled with their sizes in mm, on the size^0.45 axis.
void sieve_xtics_045(io::Figure& fig, const std::vector<double>& sizes_mm) {
  double top = 0.0;
  for (double d : sizes_mm) {
    fig.xtics.emplace_back(x045(d), fmt::format("{:g}", d));
    top = std::max(top, d);
  }
  if (top > 0.0 && !fig.xrange) fig.xrange = std::pair{0.0, x045(top) * 1.03};
  fig.extra.push_back("set xtics rotate by -60");  // the fine sieves lie close together
}

void mix_design_section(SectionWriter& w) {
  w.paragraph(
      "Volumetric relations of AASHTO R 35 / Asphalt Institute MS-2 recomputed for every laboratory specimen from "
      "its Gmm, Gmb, Gb, Pb and Gsb; where a printed value disagrees with its own inputs the printed value is "
      "shown in brackets and explained (ERRATA 4 and 5). Criteria: VMA minimum by NMAS, VFA range for 3-10 "
      "million ESALs, dust proportion 0.6-1.2 (AASHTO M 323).");
  // Rep. SP5's P0.075 from its gradation (Table 5.9).
  const auto sp5 = io::gradations_from_table(w.dataset("sp5_gradations.csv"), "blend");
  const gr::Gradation* rep = nullptr;
  const gr::Gradation* indiana = nullptr;
  for (const auto& g : sp5.gradations) {
    if (g.name == "rep_sp5") rep = &g;
    if (g.name == "indiana_sp5") indiana = &g;
  }
  if (!rep || !indiana) throw InputError("sp5_gradations.csv: needs the blends rep_sp5 and indiana_sp5");
  volumetrics_block(w, {"volumetrics_sp5.csv", "MnROAD SP5", "5.5", 12.5, "lab"}, std::nullopt);
  volumetrics_block(w, {"volumetrics_rg3.csv", "MnROAD RG3", "5.6", 12.5, "lab"}, std::nullopt);
  volumetrics_block(w, {"volumetrics_rep_sp5.csv", "Rep. SP5 (UMDSP5)", "5.11", 9.5, "lab"}, gr::passing_at(*rep, 0.075));

  // The blend.
  w.heading("Rep. SP5 blend (Tables 5.7-5.9)");
  const auto stock = io::gradations_from_table(w.dataset("stockpile_gradations.csv"), "stockpile");
  const auto prop_t = w.dataset("rep_sp5_proportions.csv");
  std::map<std::string, double> published;
  for (std::size_t r = 0; r < prop_t.rows(); ++r)
    published[prop_t.column("stockpile").text(r)] = prop_t.column("proportion_pct").value(r);
  std::vector<double> props;
  for (const auto& g : stock.gradations) {
    if (!published.count(g.name))
      throw InputError(fmt::format("rep_sp5_proportions.csv: no proportion for stockpile '{}'", g.name));
    props.push_back(published[g.name]);
  }
  const auto combined = gr::combine(stock.gradations, props, "Tables 5.7 x 5.8");
  const auto targets = blend::point_targets(*indiana);
  const auto pub_eval = blend::evaluate(stock.gradations, targets, props);
  const auto opt = blend::optimise(stock.gradations, targets);
  io::TextTable t;
  t.title = "Combined gradation, % passing: Tables 5.7 x 5.8 against Table 5.9, and the optimiser's blend";
  t.header = {"Sieve", "Size, mm", "Tables 5.7 x 5.8", "Rep. SP5 (Table 5.9)", "Difference", "Indiana SP5 (target)",
              "Optimised blend", "Control point min (M 323, 9.5 mm)", "Control point max"};
  const auto cps = gr::control_points(9.5);
  for (std::size_t i = 0; i < combined.size_mm.size(); ++i) {
    const double d = combined.size_mm[i];
    const auto printed = gr::passing_at(*rep, d);
    const auto target = gr::passing_at(*indiana, d);
    const auto o = gr::passing_at(opt.combined, d);
    // A sieve without a control point is blank; a control point without a lower or
    // upper limit shows that side as missing (an em dash), never as a number.
    Cell cp_min, cp_max;
    for (const auto& c : cps)
      if (gr::same_sieve(c.size_mm, d)) {
        cp_min = c.min_pct ? Cell::fixed(*c.min_pct, 0) : Cell::missing();
        cp_max = c.max_pct ? Cell::fixed(*c.max_pct, 0) : Cell::missing();
      }
    t.rows.push_back({gr::sieve_label(d), sieve_size_cell(d), Cell::fixed(combined.percent_passing[i], 1),
                      printed ? Cell::fixed(*printed, 1) : Cell("-"),
                      printed ? Cell::fixed(combined.percent_passing[i] - *printed, 2) : Cell(""),
                      target ? Cell::fixed(*target, 1) : Cell("-"), o ? Cell::fixed(*o, 1) : Cell("-"), cp_min, cp_max});
  }
  t.notes.push_back("— in the control-point columns: M 323 sets no limit on that side at this sieve.");
  w.table(t, "blend_rep_sp5");
  io::TextTable p;
  p.title = "Stockpile proportions: published (Table 5.8) against the constrained least-squares optimum for Indiana's SP5";
  p.header = {"Stockpile", "Published, %", "Optimised, %"};
  for (std::size_t i = 0; i < stock.gradations.size(); ++i)
    p.rows.push_back({stock.gradations[i].name, Cell::fixed(props[i], 1), Cell::fixed(opt.proportions_pct[i], 2)});
  p.rows.push_back({"Weighted SSE to Indiana SP5, %^2", Cell::fixed(pub_eval.weighted_sse, 2), Cell::fixed(opt.weighted_sse, 2)});
  const auto checks = gr::check_control_points(opt.combined, 9.5);
  p.notes.push_back(fmt::format("Control points (9.5 mm NMAS) for the optimised blend: {}; for the published blend: {}.",
                                gr::all_pass(checks) ? "all pass" : "some fail",
                                gr::all_pass(gr::check_control_points(combined, 9.5)) ? "all pass" : "some fail"));
  w.table(p, "blend_proportions");

  // 0.45-power chart.
  io::Figure f;
  f.title = "0.45-power gradation chart: Rep. SP5 against Indiana's SP5 (9.5 mm NMAS)";
  f.xlabel = "Sieve size, mm (scaled to the 0.45 power)";
  f.ylabel = "Passing, %";
  f.yrange = std::make_pair(0.0, 100.0);
  sieve_xtics_045(f, {0.075, 0.3, 0.6, 1.18, 2.36, 4.75, 9.5, 12.5});
  const double dmax = gr::maximum_size(*indiana);
  io::Series mdl;
  mdl.title = fmt::format("maximum density line ({:g} mm)", dmax);
  mdl.style = "lines";
  mdl.dash = "2";
  mdl.color = "#555555";
  mdl.x.push_back(0.0);
  mdl.y.push_back(0.0);
  for (double d : {0.075, dmax}) {
    mdl.x.push_back(x045(d));
    mdl.y.push_back(gr::max_density_passing(d, dmax));
  }
  io::Series lo, hi;
  lo.title = "M 323 control points";
  lo.style = hi.style = "points";
  lo.point_type = hi.point_type = 8;
  lo.color = hi.color = "#000000";
  for (const auto& c : cps) {
    if (c.min_pct) {
      lo.x.push_back(x045(c.size_mm));
      lo.y.push_back(*c.min_pct);
    }
    if (c.max_pct) {
      hi.x.push_back(x045(c.size_mm));
      hi.y.push_back(*c.max_pct);
    }
  }
  f.series = {gradation_series(*indiana, "Indiana SP5 (Table 5.3/5.9)", "#1f77b4", 7),
              gradation_series(*rep, "Rep. SP5 (Table 5.9)", "#d62728", 5),
              gradation_series(opt.combined, "optimised blend", "#2ca02c", 9), mdl, lo, hi};
  f.key = "top left";
  w.figure(f, "gradation_045_rep_sp5", "Rep. SP5 and Indiana SP5 gradations on the 0.45-power chart with the M 323 control points");
}

}  // namespace mix::report::detail
