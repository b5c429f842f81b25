// Report section: the DEM prediction of the gyratory compaction curve for the dataset
// gradations that have a measured curve — Rep. SP5 (Table 5.9 gradation, Table 5.11
// volumetrics, Table 5.10 curve) and Indiana SP5 Cat 3 N50 (Table 5.3 gradation,
// Table 4.1 volumetrics, Eq 4.4 with Table 4.2's parameters).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mix/compaction.hpp"
#include "mix/dem/gyratory.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/gradation_table.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;

// The default mould (the calibration's, 2.79 d_max) keeps the whole report to minutes on
// two cores; `mixtool dem predict` runs larger ones (up to the full 150 mm mould).
constexpr int kGyrations = 50;
constexpr int kReplicates = 3;  // seeds 1-3, as `mixtool dem predict` by default

struct Case {
  std::string name, source;
  dem::MixDesign mix;
  std::vector<int> n_meas;
  std::vector<double> meas;
  std::string measured_label;
  // The same specimens with the AASHTO T 312 / R 35 correction to their measured Gmb
  // (empty when the measurement is a model curve).
  std::vector<double> meas_corrected;
  bool measured_is_model = false;  // the "measured" curve is a model (Eq 4.4): drawn as a line
};

}  // namespace

void dem_section(SectionWriter& w) {
  std::vector<Case> cases;
  {
    Case c;
    c.name = "Rep. SP5 (UMDSP5)";
    c.source = "gradation Table 5.9 (rep_sp5), volumetrics Table 5.11 (Pb 5.7 %, Gsb 2.72, Gb 1.03, Gmm 2.504)";
    const auto set = io::gradations_from_table(w.dataset("sp5_gradations.csv"), "blend");
    for (const auto& g : set.gradations)
      if (g.name == "rep_sp5") c.mix.gradation = g;
    if (c.mix.gradation.size_mm.empty()) throw InputError("sp5_gradations.csv: no rep_sp5 blend");
    c.mix.pb_pct = 5.7;
    c.mix.gsb = 2.72;
    c.mix.gb = 1.03;
    c.mix.gmm = 2.504;
    // Measured: the mean of the two Table 5.10 specimens (printed, uncorrected %Gmm).
    const auto t = w.dataset("compaction_rep_sp5.csv");
    std::map<int, std::pair<double, int>> acc;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      auto& a = acc[static_cast<int>(t.column("gyration").value(r))];
      a.first += t.column("percent_gmm").value(r);
      a.second += 1;
    }
    for (const auto& [n, a] : acc)
      if (n <= kGyrations) {
        c.n_meas.push_back(n);
        c.meas.push_back(a.first / a.second);
      }
    c.measured_label = "Table 5.10 (mean of 2 specimens)";
    // Corrected: %Gmm(N) = 100 Gmb_measured h_final / (h(N) Gmm) per specimen (Table 5.11 Gmb)
    const auto vol = w.dataset("volumetrics_rep_sp5.csv");
    std::map<std::string, double> gmb;
    for (std::size_t r = 0; r < vol.rows(); ++r) {
      std::string id = vol.column("specimen").text(r);
      id.erase(std::remove(id.begin(), id.end(), '.'), id.end());
      gmb[id] = vol.column("gmb").value(r);
    }
    std::map<std::string, compaction::Specimen> specimens;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const std::string name = t.column("specimen").text(r);
      auto& sp = specimens[name];
      sp.id = name;
      sp.gyrations.push_back(t.column("gyration").value(r));
      sp.height_mm.push_back(t.column("height_mm").value(r));
    }
    std::map<int, std::pair<double, int>> corr;
    for (auto& [name, sp] : specimens) {
      std::string id = name;
      id.erase(std::remove(id.begin(), id.end(), '.'), id.end());
      const auto g = gmb.find(id);
      if (g == gmb.end()) throw InputError(fmt::format("volumetrics_rep_sp5.csv: no Gmb for specimen '{}'", name));
      sp.gmm = c.mix.gmm;
      sp.gmb_final = g->second;
      sp.mass_g = 4800.0;  // Section 5.2
      const auto curve = compaction::compute_curve(sp);
      for (std::size_t i = 0; i < curve.N.size(); ++i) {
        auto& a = corr[static_cast<int>(curve.N[i])];
        a.first += curve.percent_gmm[i];
        a.second += 1;
      }
    }
    for (int n : c.n_meas) c.meas_corrected.push_back(corr.at(n).first / corr.at(n).second);
    cases.push_back(c);
  }
  {
    Case c;
    c.name = "Indiana SP5 Cat 3 N50";
    c.source = "gradation Table 5.3, volumetrics Table 4.1 (Cat3 9.5 mm N50), measured curve Eq 4.4 with Table 4.2";
    const auto set = io::gradations_from_table(w.dataset("indiana_sp5_mix_design.csv"));
    c.mix.gradation = set.gradations.at(0);
    const auto d = w.dataset("indiana_sp5_designs.csv");
    bool found = false;
    for (std::size_t r = 0; r < d.rows(); ++r)
      if (d.column("design").text(r) == "Cat3_9.5mm_N50") {
        c.mix.pb_pct = d.column("binder_content_pct").value(r);
        c.mix.gsb = d.column("gsb").value(r);
        c.mix.gmm = d.column("gmm").value(r);
        found = true;
      }
    if (!found) throw InputError("indiana_sp5_designs.csv: no design Cat3_9.5mm_N50");
    c.mix.gb = 1.03;  // Table 4.1 gives no Gb; the value of Tables 5.5-5.11
    const auto p = w.dataset("compaction_model_params.csv");
    for (std::size_t r = 0; r < p.rows(); ++r)
      if (p.column("curve").text(r) == "Cat3:N50")
        for (int n = 1; n <= kGyrations; ++n) {
          c.n_meas.push_back(n);
          c.meas.push_back(compaction::eq44_percent_gmm(n, p.column("phi_0").value(r), p.column("b").value(r),
                                                        p.column("tau_0").value(r)));
        }
    c.measured_label = "Eq 4.4, Table 4.2 Cat3:N50";
    c.measured_is_model = true;
    cases.push_back(c);
  }

  const dem::GyratorySettings defaults;
  w.paragraph(fmt::format(
      "The embedded DEM (report Chapters 3-4: Hertz-Mindlin contacts, FAM lubrication with the mu(I, Iv) "
      "rheology, composite particles, gyratory mould tilted 1.25 degrees at 30 rpm under 600 kPa) predicts the "
      "compaction curve of each dataset gradation that has a measured curve. The FAM conserves its volume: the "
      "air voids are taken to be in the FAM and dilate it (x_air = V_air/V_FAM in Eqs 3.12-3.14), so the FAM "
      "jams and the curve flattens as the air voids close. The parameters are the defaults, which are the "
      "calibration on Indiana Cat 3 N50 only (FAM scale {:.3g}, mu = {:.3g}, R2/R1 = {:.3g}; e = 0.2, 250 cP; "
      "Young's modulus divided by {:g} during compaction, within about 0.3 %Gmm of the full modulus), as the report "
      "calibrates on its Indiana mixes; Rep. SP5 is then a prediction, not a fit. Each curve is the mean of {} "
      "specimens over {} gyrations, each in a mould {:g} times the gradation's maximum size d_max, the mould the "
      "calibration was made in (300 coarse particles of Cat 3 N50), so that every mix is predicted in the same "
      "mould relative to its particles. The measured Table 5.10 %Gmm are the printed, "
      "uncorrected values (see the compaction section), which lie 1-2.5 %Gmm below the corrected densities. The "
      "calibration target is on the corrected basis: Eq 4.4 for Cat 3 N50 gives 94.7 %Gmm at N = 50, where Table 4.1 "
      "designs Va = 4.9 % (95.1 %Gmm), so the like-for-like comparison for Rep. SP5 is the corrected curve.",
      defaults.fam_scale, defaults.material.friction, defaults.shape_ratio, defaults.stiffness_reduction, kReplicates,
      kGyrations, defaults.mould_diameter_dmax));
  io::TextTable summary;
  summary.title = "DEM predictions against the measured curves";
  summary.header = {"Mixture", "Inputs", "Particles", "Mould D, mm", "Initial %Gmm (N = 0)", "Predicted %Gmm at the last gyration",
                    "Measured %Gmm at the last gyration", "RMSE over N = 1-50, %Gmm",
                    "RMSE against the T 312-corrected measurement, %Gmm", "Inertial number I", "Viscous number Iv",
                    "Mean overlap, % of d", "Wall time (all specimens), s"};
  for (const auto& c : cases) {
    w.progress(fmt::format("DEM: {} ({} gyrations)", c.name, kGyrations));
    dem::GyratorySettings s;
    s.gyrations = kGyrations;
    s.threads = 2;
    s.seed = 1;
    const std::string name = c.name;
    const auto* prog = &w;
    s.progress = [prog, name](double f, const std::string& phase) {
      prog->progress(fmt::format("DEM {}: {} {:.0f}%", name, phase, 100 * f));
    };
    const auto rs = dem::simulate_replicates(c.mix, s, kReplicates);
    const auto& r = rs.runs.front();
    // A packing denser than voidless mix is not physical: never report it as a prediction.
    for (std::size_t i = 0; i < rs.mean.size(); ++i)
      if (!(rs.mean[i] <= 100.0))
        throw NumericalError(fmt::format("{}: the DEM run reached {:.1f} %Gmm at N = {} (above 100 %Gmm is not "
                                         "physical); the prediction is withheld",
                                         c.name, rs.mean[i], rs.gyration[i]));
    double wall = 0;
    for (const auto& run : rs.runs) wall += run.wall_seconds;
    const double rmse = dem::curve_rmse(rs.gyration, rs.mean, c.n_meas, c.meas);
    const double rmse_corrected =
        c.meas_corrected.empty() ? NAN : dem::curve_rmse(rs.gyration, rs.mean, c.n_meas, c.meas_corrected);
    w.finding(fmt::format("{}: predicted {:.2f} %Gmm at N = {} against {:.2f} measured ({}); RMSE {:.2f} %Gmm{}", c.name,
                          rs.mean.back(), rs.gyration.back(), c.meas.back(), c.measured_label, rmse,
                          std::isfinite(rmse_corrected) ? fmt::format(" ({:.2f} against the T 312-corrected curve)",
                                                                      rmse_corrected)
                                                        : std::string()));
    summary.rows.push_back({c.name, c.source, Cell::integer((long long)r.particles), Cell::fixed(r.diameter_mm, 1),
                            Cell::fixed(r.initial_percent_gmm, 2), Cell::fixed(rs.mean.back(), 2),
                            Cell::fixed(c.meas.back(), 2), Cell::fixed(rmse, 2),
                            c.meas_corrected.empty() ? Cell::missing() : Cell::fixed(rmse_corrected, 2),
                            Cell::sci(r.inertial_number, 1),
                            Cell::sci(r.viscous_number, 1), Cell::fixed(100 * r.mean_overlap_ratio, 2),
                            Cell::fixed(wall, 1)});
    io::Figure f;
    f.title = fmt::format("{}: DEM-predicted and measured gyratory compaction", c.name);
    f.xlabel = "Gyrations, N";
    f.ylabel = "%Gmm";
    f.key = "bottom right";
    io::Series pred, meas;
    pred.title = fmt::format("DEM, mean of {} specimens ({} particles, D = {:.0f} mm)", kReplicates, r.particles, r.diameter_mm);
    pred.style = "linespoints";
    pred.color = "#d62728";
    for (std::size_t i = 0; i < rs.gyration.size(); ++i) {
      pred.x.push_back(rs.gyration[i]);
      pred.y.push_back(rs.mean[i]);
    }
    meas.title = c.measured_label;
    meas.style = c.measured_is_model ? "lines" : "points";
    meas.line_width = 2;
    meas.color = "#1f77b4";
    for (std::size_t i = 0; i < c.n_meas.size(); ++i) {
      meas.x.push_back(c.n_meas[i]);
      meas.y.push_back(c.meas[i]);
    }
    io::Series band;  // the spread of the replicate specimens around the mean
    band.title = fmt::format("DEM mean +/- 1 SD of the {} specimens", kReplicates);
    band.style = "filledcurves";
    band.color = pred.color;
    for (std::size_t i = 0; i < rs.gyration.size() && i < rs.stdev.size(); ++i) {
      band.x.push_back(rs.gyration[i]);
      band.y.push_back(rs.mean[i]);
      band.y_low.push_back(rs.mean[i] - rs.stdev[i]);
      band.y_high.push_back(rs.mean[i] + rs.stdev[i]);
    }
    f.series = {band, pred, meas};
    if (!c.meas_corrected.empty()) {
      io::Series corr;
      corr.title = "the same, corrected to the measured Gmb (AASHTO T 312)";
      corr.style = "points";
      corr.color = "#2ca02c";
      corr.x = meas.x;
      corr.y = c.meas_corrected;
      f.series.push_back(corr);
    }
    const std::string id = c.name.find("Rep") != std::string::npos ? "dem_rep_sp5" : "dem_indiana_cat3_n50";
    w.figure(f, id, fmt::format("{}: DEM prediction against {} (RMSE {:.2f} %Gmm)", c.name, c.measured_label, rmse));
  }
  summary.notes.push_back("— in the corrected RMSE: the reference is a model curve (Eq 4.4), not specimens to correct.");
  w.table(summary, "dem_predictions");
}

}  // namespace mix::report::detail
