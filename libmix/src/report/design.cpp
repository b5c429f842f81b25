// The tables, JSON and figures of a mix design: mixtool design and the report's design
// study print the same (mix/report/design.hpp).
#include "mix/report/design.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace mix::report {

namespace ds = mix::design;
namespace gr = mix::gradation;
using mix::io::Cell;

io::Document design_document(const ds::Request& r, const ds::Result& res, const DesignRunInfo& info) {
  const auto& p = res.plan;
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format(
      "mixtool design: {} ({} stockpiles), {} candidates x {} Pb levels x {} specimen(s) = {} DEM tasks "
      "({} run now, {} from the state file; {})",
      info.input, r.stockpiles.size(), res.candidates.size(), p.pb_levels_pct.size(), r.specimens, res.tasks, info.tasks_run,
      info.tasks_from_state,
      info.ranks > 1 ? fmt::format("MPI, {} ranks", info.ranks)
                     : fmt::format("{} concurrent x {} thread(s)", info.jobs, r.dem.threads)));
  doc.preamble.push_back(fmt::format(
      "Gse {:.3f}{}, Gb {:g}; Ninitial {}, Ndesign {}, Nmax {} ({}); target {:g} % air voids at Ndesign; "
      "NMAS {:g} mm; DEM {}, seeds {}..{}",
      p.gse, r.gse ? "" : fmt::format(" (from Gmm {:g} at Pb {:g} %, AASHTO R 35)", *r.measured_gmm, *r.measured_pb_pct), r.gb,
      p.levels.ninitial, p.levels.ndesign, p.levels.nmax, p.levels.note.empty() ? p.levels.table : p.levels.note, r.target_va_pct,
      p.nmas_mm,
      r.dem.particles > 0 ? fmt::format("{} particles", r.dem.particles)
      : r.dem.diameter_mm > 0 ? fmt::format("mould D = {:g} mm", r.dem.diameter_mm)
                              : fmt::format("mould {:g} d_max", r.dem.mould_diameter_dmax),
      r.seed, r.seed + std::uint64_t(r.specimens) - 1));

  mix::io::TextTable rt;
  rt.title = "Ranked candidate designs at the binder content of the target air voids";
  rt.id = "design_ranking";
  rt.header = {"Rank", "Candidate", "Origin", "Side of MDL", "Pb %", "Pb SE %", "Gmm", "VMA %", "VFA %",
               "Pbe %", "DP", "%Gmm Nini", "%Gmm Nmax", "Criteria", "Tied with"};
  mix::io::TextTable ct;
  ct.title = "Superpave criteria at the predicted optimum (AASHTO M 323 / R 35)";
  ct.id = "design_criteria";
  ct.header = {"Candidate", "Criterion", "Value", "Min", "Max", "Pass"};
  nlohmann::json jc = nlohmann::json::array();
  auto opt = [](const std::optional<double>& v, int dec) { return v ? Cell::fixed(*v, dec) : Cell::missing(); };
  for (const auto& c : res.candidates) {
    const auto& k = c.candidate;
    nlohmann::json j{{"rank", c.rank}, {"candidate", k.name}, {"origin", k.origin}, {"side_of_mdl", ds::side_of_mdl(k)},
                     {"proportions_pct", k.proportions_pct}, {"gsb", k.gsb}, {"mdl_deviation_pct", k.mdl_deviation_pct},
                     {"tied_with", c.tied_with}};
    if (k.bailey) j["bailey"] = {{"ca", k.bailey->ca_ratio}, {"fac", k.bailey->fac_ratio}, {"faf", k.bailey->faf_ratio}};
    nlohmann::json jl = nlohmann::json::array();
    for (const auto& l : c.levels)
      jl.push_back({{"pb_pct", l.pb_pct}, {"gmm", l.gmm}, {"percent_gmm_ninitial", l.gmm_ninitial},
                    {"percent_gmm_ndesign", l.gmm_ndesign}, {"percent_gmm_nmax", l.gmm_nmax}, {"va_pct", l.va_pct},
                    {"va_sd", l.va_sd ? nlohmann::json(*l.va_sd) : nlohmann::json()}, {"vma_pct", l.vma_pct},
                    {"curve", l.curve}});
    j["levels"] = jl;
    if (c.optimum) {
      const auto& m = *c.optimum;
      std::string crit = m.passes ? "all pass" : "fails:";
      nlohmann::json jk = nlohmann::json::array();
      for (const auto& x : m.checks) {
        if (!x.pass) crit += " " + x.name;
        ct.rows.push_back({Cell(k.name), Cell(x.name), Cell::fixed(x.value, x.name == "Dust proportion" ? 2 : 1),
                           opt(x.min, 1), opt(x.max, 1), Cell(x.pass ? "yes" : "no")});
        jk.push_back({{"name", x.name}, {"value", x.value}, {"min", x.min ? nlohmann::json(*x.min) : nlohmann::json()},
                      {"max", x.max ? nlohmann::json(*x.max) : nlohmann::json()}, {"pass", x.pass}});
      }
      rt.rows.push_back({Cell::integer(c.rank), Cell(k.name), Cell(k.origin), Cell(ds::side_of_mdl(k)),
                         Cell::fixed(m.pb_pct, 2), opt(m.pb_se, 2), Cell::fixed(m.gmm, 3), Cell::fixed(m.vma_pct, 1),
                         Cell::fixed(m.vfa_pct, 1), Cell::fixed(m.pbe_pct, 2), opt(m.dust_proportion, 2),
                         Cell::fixed(m.gmm_ninitial, 1), Cell::fixed(m.gmm_nmax, 1), Cell(crit),
                         c.tied_with.empty() ? Cell::missing() : Cell(fmt::format("{}", fmt::join(c.tied_with, " ")))});
      j["optimum"] = {{"pb_pct", m.pb_pct}, {"pb_se", m.pb_se ? nlohmann::json(*m.pb_se) : nlohmann::json()},
                      {"gmm", m.gmm}, {"vma_pct", m.vma_pct}, {"vfa_pct", m.vfa_pct}, {"pbe_pct", m.pbe_pct},
                      {"dust_proportion", m.dust_proportion ? nlohmann::json(*m.dust_proportion) : nlohmann::json()},
                      {"percent_gmm_ninitial", m.gmm_ninitial}, {"percent_gmm_nmax", m.gmm_nmax}, {"checks", jk},
                      {"passes", m.passes}};
    } else {
      std::vector<Cell> row{Cell::integer(c.rank), Cell(k.name), Cell(k.origin), Cell(ds::side_of_mdl(k))};
      for (int i = 0; i < 9; ++i) row.push_back(Cell::missing());
      row.push_back(Cell("target Va not reached"));
      row.push_back(Cell::missing());
      rt.rows.push_back(row);
      rt.notes.push_back(fmt::format("{}: {}", k.name, c.note));
      j["optimum"] = nullptr;
      j["note"] = c.note;
    }
    jc.push_back(j);
  }
  if (r.specimens < 2)
    rt.notes.push_back("One specimen per Pb: no spread, so ties cannot be judged (use specimens = 3)");
  else
    rt.notes.push_back("Pb SE: SD of the mean Va over |dVa/dPb|; tied when the Pb differ by less than 2 sqrt(SE_a^2 + SE_b^2)");
  rt.notes.push_back("Ranked: all criteria met first, then fewer failures, then the lower Pb");
  doc.tables.push_back(rt);

  mix::io::TextTable kt;
  kt.title = "Candidate blends (proportions %, Bailey ratios, Vavrik et al. 2002)";
  kt.id = "design_candidates";
  kt.header = {"Candidate", "Origin"};
  for (const auto& s : r.stockpiles) kt.header.push_back(s.name + " %");
  for (const char* h : {"Gsb", "Mean P - P_MDL %", "CA", "FAc", "FAf", "P0.075 %"}) kt.header.push_back(h);
  for (const auto& c : res.candidates) {
    const auto& k = c.candidate;
    std::vector<Cell> row{Cell(k.name), Cell(k.origin)};
    for (double v : k.proportions_pct) row.push_back(Cell::fixed(v, 1));
    row.push_back(Cell::fixed(k.gsb, 3));
    row.push_back(Cell::fixed(k.mdl_deviation_pct, 2));
    if (k.bailey) {
      row.push_back(Cell::fixed(k.bailey->ca_ratio, 2));
      row.push_back(Cell::fixed(k.bailey->fac_ratio, 2));
      row.push_back(Cell::fixed(k.bailey->faf_ratio, 2));
    } else {
      for (int i = 0; i < 3; ++i) row.push_back(Cell::missing());
    }
    row.push_back(opt(k.p0075_pct, 1));
    kt.rows.push_back(row);
  }
  doc.tables.push_back(kt);

  mix::io::TextTable lt;
  lt.title = "Predicted volumetrics per binder content (DEM, mean of the specimens)";
  lt.id = "design_levels";
  lt.header = {"Candidate", "Pb %", "Gmm", "%Gmm Nini", "%Gmm Ndes", "%Gmm Nmax", "Va %", "Va SD %", "VMA %"};
  for (const auto& c : res.candidates)
    for (const auto& l : c.levels)
      lt.rows.push_back({Cell(c.candidate.name), Cell::fixed(l.pb_pct, 2), Cell::fixed(l.gmm, 3), Cell::fixed(l.gmm_ninitial, 2),
                         Cell::fixed(l.gmm_ndesign, 2), Cell::fixed(l.gmm_nmax, 2), Cell::fixed(l.va_pct, 2), opt(l.va_sd, 2),
                         Cell::fixed(l.vma_pct, 2)});
  doc.tables.push_back(lt);
  doc.tables.push_back(ct);
  doc.json = {{"candidates", jc},
              {"gse", p.gse},
              {"ninitial", p.levels.ninitial},
              {"ndesign", p.levels.ndesign},
              {"nmax", p.levels.nmax},
              {"target_va_pct", r.target_va_pct},
              {"pb_levels_pct", p.pb_levels_pct},
              {"tasks_total", res.tasks},
              {"tasks_run", info.tasks_run},
              {"tasks_from_state", info.tasks_from_state}};
  return doc;
}

std::vector<DesignFigure> design_figures(const ds::Request& r, const ds::Result& res) {
  std::vector<DesignFigure> made;
  {  // 0.45-power chart of the candidates
    mix::io::Figure f;
    f.title = "Candidate blends (0.45-power chart)";
    f.extra.push_back("set xlabel 'Sieve size, mm (axis scaled to size^{0.45})'");
    f.ylabel = "Percent passing, %";
    f.yrange = std::pair{0.0, 100.0};
    f.key = "bottom right";
    const auto& g0 = res.candidates.front().candidate.combined;
    const double dmax = gr::maximum_size(g0);
    for (double d : g0.size_mm) f.xtics.emplace_back(std::pow(d, 0.45), fmt::format("{:g}", d));
    mix::io::Series mdl;
    mdl.title = fmt::format("Maximum density line (D = {:g} mm)", dmax);
    mdl.style = "lines";
    mdl.dash = "2";
    mdl.color = "#555555";
    mdl.x = {0.0, std::pow(dmax, 0.45)};
    mdl.y = {0.0, 100.0};
    f.series.push_back(mdl);
    mix::io::Series band;
    band.title = "Gradation limits";
    band.style = "yerrorbars";
    band.color = "#d62728";
    band.point_type = 0;
    for (const auto& l : res.plan.limits) {
      band.x.push_back(std::pow(l.size_mm, 0.45));
      const double lo = l.min_pct.value_or(0), hi = l.max_pct.value_or(100);
      band.y.push_back(0.5 * (lo + hi));
      band.y_low.push_back(lo);
      band.y_high.push_back(hi);
    }
    f.series.push_back(band);
    for (const auto& c : res.candidates) {
      mix::io::Series s;
      s.title = fmt::format("{} ({})", c.candidate.name, c.candidate.origin);
      for (std::size_t i = 0; i < c.candidate.combined.size_mm.size(); ++i) {
        s.x.push_back(std::pow(c.candidate.combined.size_mm[i], 0.45));
        s.y.push_back(c.candidate.combined.percent_passing[i]);
      }
      f.series.push_back(s);
    }
    made.push_back({"design_gradations", std::move(f)});
  }
  {  // Pb vs Va
    mix::io::Figure f;
    f.title = fmt::format("Air voids at Ndesign = {} against binder content", res.plan.levels.ndesign);
    f.xlabel = "Binder content Pb, % of mix";
    f.ylabel = "Air voids Va, %";
    f.key = "top right";
    for (const auto& c : res.candidates) {
      mix::io::Series s;
      s.title = c.candidate.name;
      for (const auto& l : c.levels) {
        s.x.push_back(l.pb_pct);
        s.y.push_back(l.va_pct);
      }
      f.series.push_back(s);
    }
    f.extra.push_back(fmt::format("set arrow from graph 0, first {0:g} to graph 1, first {0:g} nohead dt 2", r.target_va_pct));
    made.push_back({"design_pb_va", std::move(f)});
  }
  {  // curves at the Pb levels
    mix::io::Figure f;
    f.title = "Predicted gyratory compaction curves (DEM, mean of the specimens)";
    f.xlabel = "Gyrations, N";
    f.ylabel = "%Gmm";
    f.logx = true;
    f.key = "bottom right";
    for (const auto& c : res.candidates)
      for (const auto& l : c.levels) {
        mix::io::Series s;
        s.title = fmt::format("{} Pb {:g} %", c.candidate.name, l.pb_pct);
        s.style = "lines";
        for (std::size_t n = 0; n < l.curve.size(); ++n) {
          s.x.push_back(double(n + 1));
          s.y.push_back(l.curve[n]);
        }
        f.series.push_back(s);
      }
    made.push_back({"design_curves", std::move(f)});
  }
  return made;
}

}  // namespace mix::report
