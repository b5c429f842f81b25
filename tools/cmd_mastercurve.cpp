// mixtool mastercurve: |E*| (sigmoid, Richards) and creep-stiffness (power, T 313
// polynomial, CAM) master curves by time-temperature superposition, one per mix;
// figures through gnuplot; --save / --predict for a saved fit.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/figure.hpp"
#include "mix/io/mastercurve_table.hpp"
#include "mix/io/output.hpp"
#include "mix/mastercurve.hpp"

namespace mixtool {
namespace {

namespace mc = mix::mastercurve;
using mix::io::Cell;
using mix::io::json_number;

struct MasterOptions {
  InputOptions in;
  OutputOptions out;
  std::optional<double> tref;
  std::string shift;  // default: polynomial, or free for a single temperature
  std::string model;  // default by data kind
  std::string mixes;
  bool residuals = false;
  std::string figures;
  std::string figure_format = "svg";
  std::string save;
  std::vector<std::string> predict;
  double creep_time = mc::Options{}.creep_time_s;  // the library default
};

using Named = mc::NamedCurve;

std::string temp_text(double t) { return fmt::format("{:g}", t); }

// ---- saved fit (mix::mastercurve::save / load) -----------------------------------------

std::vector<Named> load_saved(const std::string& path) { return mc::load(mix::io::read_file(path), path); }

// A saved fit is recognised by its extension (FILE.json); anything else is a CSV.
bool looks_like_json(const std::string& path) { return path.size() >= 5 && path.substr(path.size() - 5) == ".json"; }

// ---- figures -----------------------------------------------------------------------

std::string file_stem(const std::string& mix) {
  std::string s;
  for (char c : mix) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return s.empty() ? "mix" : s;
}

std::vector<std::pair<double, double>> curve_line(const mc::Curve& c, double lo, double hi) {
  std::vector<std::pair<double, double>> v;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    const double X = std::log10(lo) + (std::log10(hi) - std::log10(lo)) * i / n;
    v.emplace_back(std::pow(10.0, X), std::pow(10.0, mc::log10_master(c, X)));
  }
  return v;
}

std::vector<std::filesystem::path> write_figures(const std::vector<std::pair<std::string, mc::Fit>>& fits, bool creep,
                                                 const MasterOptions& o) {
  namespace fs = std::filesystem;
  const fs::path dir(o.figures);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw mix::IoError(fmt::format("{}: cannot create the figure directory ({})", o.figures, ec.message()));
  const auto formats = mix::io::figure_formats(o.figure_format);
  std::vector<fs::path> written;
  const std::string unit = fits.front().second.curve.unit;
  const double tref = fits.front().second.curve.tref_C;
  const std::string xlab = creep ? fmt::format("Reduced time at {} °C, s", temp_text(tref))
                                 : fmt::format("Reduced frequency at {} °C, Hz", temp_text(tref));
  const std::string ylab = creep ? fmt::format("Creep stiffness S(t), {}", unit) : fmt::format("|E*|, {}", unit);
  static const std::vector<std::string> palette{"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                                "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  mix::io::Figure all;
  all.title = creep ? "Creep stiffness master curves" : "Dynamic modulus master curves";
  all.xlabel = xlab;
  all.ylabel = ylab;
  all.logx = all.logy = true;
  all.key = creep ? "top right" : "top left";
  std::size_t idx = 0;
  for (const auto& [mix, f] : fits) {
    double lo = INFINITY, hi = 0.0;
    for (const auto& p : f.points) lo = std::min(lo, p.reduced_x), hi = std::max(hi, p.reduced_x);
    const auto line = curve_line(f.curve, lo / 2.0, hi * 2.0);
    mix::io::Figure fig;
    fig.title = fmt::format("{} master curve ({}, {} shift factors)", mix, mc::model_name(f.curve.model),
                            mc::shift_name(f.curve.shift));
    fig.xlabel = xlab;
    fig.ylabel = ylab;
    fig.logx = fig.logy = true;
    fig.key = creep ? "top right" : "bottom right";
    std::size_t ti = 0;
    for (const auto& sf : f.shift_factors) {
      mix::io::Series s;
      s.title = fmt::format("{} °C (shifted)", temp_text(sf.temperature_C));
      s.style = "points";
      s.color = palette[ti++ % palette.size()];
      s.point_type = 7;
      for (const auto& p : f.points)
        if (p.temperature_C == sf.temperature_C) s.x.push_back(p.reduced_x), s.y.push_back(p.measured);
      fig.series.push_back(s);
    }
    mix::io::Series fitted;
    fitted.title = "fitted master curve";
    fitted.style = "lines";
    fitted.color = "#000000";
    for (auto [x, y] : line) fitted.x.push_back(x), fitted.y.push_back(y);
    fig.series.push_back(fitted);
    auto files = mix::io::write_figure(fig, dir / ("mastercurve_" + file_stem(mix)), formats);
    written.insert(written.end(), files.images.begin(), files.images.end());

    mix::io::Figure sh;
    sh.title = fmt::format("{} shift factors ({}, Tref = {} °C)", mix, mc::shift_name(f.curve.shift), temp_text(tref));
    sh.xlabel = "Temperature, °C";
    sh.ylabel = "log10 a_T";
    sh.key = "top right";
    mix::io::Series pts;
    pts.title = "fitted log10 a_T ± SE";
    pts.style = "yerrorbars";
    pts.color = "#1f77b4";
    for (const auto& sf : f.shift_factors) {
      pts.x.push_back(sf.temperature_C);
      pts.y.push_back(sf.log10_aT);
      pts.y_low.push_back(sf.log10_aT - sf.std_error);
      pts.y_high.push_back(sf.log10_aT + sf.std_error);
    }
    sh.series.push_back(pts);
    mix::io::Series model;
    model.title = std::string(mc::shift_name(f.curve.shift));
    model.style = "lines";
    model.color = "#000000";
    if (f.curve.shift == mc::Shift::free) {
      model.x = pts.x;
      model.y = pts.y;
    } else {
      const double t0 = f.shift_factors.front().temperature_C - 5, t1 = f.shift_factors.back().temperature_C + 5;
      for (int i = 0; i <= 100; ++i) {
        const double T = t0 + (t1 - t0) * i / 100.0;
        double v = NAN;
        try {
          v = mc::log10_shift(f.curve, T);
        } catch (const mix::Error&) {
        }
        if (std::isfinite(v)) model.x.push_back(T), model.y.push_back(v);
      }
    }
    sh.series.push_back(model);
    files = mix::io::write_figure(sh, dir / ("shift_" + file_stem(mix)), formats);
    written.insert(written.end(), files.images.begin(), files.images.end());

    mix::io::Series s;
    s.title = mix;
    s.style = "lines";
    s.color = palette[idx++ % palette.size()];
    s.line_width = 2.0;
    for (auto [x, y] : line) s.x.push_back(x), s.y.push_back(y);
    all.series.push_back(s);
  }
  auto files = mix::io::write_figure(all, dir / "mastercurve_all", formats);
  written.insert(written.end(), files.images.begin(), files.images.end());
  return written;
}

// ---- predictions -------------------------------------------------------------------

std::vector<std::pair<double, double>> parse_predictions(const std::vector<std::string>& items, bool creep) {
  std::vector<std::pair<double, double>> out;
  for (const auto& item : items) {
    const auto parts = split_list(item);
    double T = NAN, x = NAN;
    bool ok = parts.size() == 2;
    if (ok) {
      try {
        std::size_t a = 0, b = 0;
        T = std::stod(parts[0], &a);
        x = std::stod(parts[1], &b);
        ok = a == parts[0].size() && b == parts[1].size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok)
      throw mix::InputError(fmt::format("--predict '{}': expected T,{} (temperature in °C, {}), e.g. --predict 6,10",
                                        item, creep ? "t" : "f", creep ? "time in s" : "frequency in Hz"));
    out.emplace_back(T, x);
  }
  return out;
}

void add_predictions(mix::io::Document& doc, const std::vector<Named>& curves, bool creep,
                     const std::vector<std::pair<double, double>>& at) {
  mix::io::TextTable t;
  const std::string unit = curves.front().curve.unit;
  t.title = creep ? "Predicted creep stiffness" : "Predicted dynamic modulus";
  t.id = "predictions";
  if (creep)
    t.header = {"mix", "temperature_C", "time_s", "log10_aT", "reduced_time_s", "stiffness_" + unit, "se_log10",
                "ci95_low_" + unit, "ci95_high_" + unit, "m_value", "m_value_se"};
  else
    t.header = {"mix", "temperature_C", "frequency_Hz", "log10_aT", "reduced_frequency_Hz", "estar_" + unit, "se_log10",
                "ci95_low_" + unit, "ci95_high_" + unit};
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& n : curves)
    for (const auto& point : at) {
      const double T = point.first, x = point.second;  // not a structured binding: clang 14 cannot capture one
      const auto p = [&] {
        try {
          return mc::predict(n.curve, T, x);
        } catch (const mix::Error& e) {
          mix::rethrow_with_message(e, fmt::format("--predict {:g},{:g}: mix '{}': {}", T, x, n.mix, e.what()));
        }
      }();
      std::vector<Cell> row{n.mix, Cell::sig(T, 6), Cell::sig(x, 6), Cell::fixed(p.log10_aT, 3), Cell::sig(p.reduced_x, 4),
                            Cell::sig(p.modulus, 4), Cell::sig(p.se_log10, 3), Cell::sig(p.lower, 4), Cell::sig(p.upper, 4)};
      nlohmann::json j{{"mix", n.mix},
                       {"temperature_C", T},
                       {creep ? "time_s" : "frequency_Hz", x},
                       {"log10_aT", json_number(p.log10_aT)},
                       {creep ? "reduced_time_s" : "reduced_frequency_Hz", json_number(p.reduced_x)},
                       {"modulus", json_number(p.modulus)},
                       {"se_log10", json_number(p.se_log10)},
                       {"ci95_low", json_number(p.lower)},
                       {"ci95_high", json_number(p.upper)}};
      if (creep) {
        row.push_back(Cell::fixed(p.m_value, 3));
        row.push_back(Cell::sig(p.m_value_se, 2));
        j["m_value"] = json_number(p.m_value);
        j["m_value_se"] = json_number(p.m_value_se);
      }
      t.rows.push_back(row);
      arr.push_back(j);
    }
  t.notes.push_back("95 % confidence interval of the mean curve (delta method on the parameter covariance, Student t)");
  doc.tables.push_back(t);
  doc.json["predictions"] = arr;
}

// ---- fitting -----------------------------------------------------------------------

void run_predict_saved(const MasterOptions& o) {
  auto curves = load_saved(o.in.file);
  if (!o.mixes.empty()) {
    std::vector<Named> keep;
    for (const auto& m : split_list(o.mixes)) {
      auto it = std::find_if(curves.begin(), curves.end(), [&](const Named& n) { return n.mix == m; });
      if (it == curves.end()) throw mix::InputError(fmt::format("{}: no curve for mix '{}'", o.in.file, m));
      keep.push_back(*it);
    }
    curves = keep;
  }
  const bool creep = mc::is_creep(curves.front().curve.model);
  mix::io::Document doc;
  const auto& c0 = curves.front().curve;
  doc.preamble.push_back(fmt::format("mixtool mastercurve: {} (saved {} master curve, {} shift factors, Tref = {} °C, {})",
                                     o.in.file, mc::model_name(c0.model), mc::shift_name(c0.shift), temp_text(c0.tref_C),
                                     c0.unit));
  doc.json["source"] = o.in.file;
  doc.json["kind"] = creep ? "creep" : "estar";
  doc.json["unit"] = c0.unit;
  add_predictions(doc, curves, creep, parse_predictions(o.predict, creep));
  emit(doc, o.out);
}

// The curves asked for (--mix), in the order given; every curve of the file without it.
std::vector<mix::io::MastercurveSet> selected_sets(const mix::io::MastercurveTable& data, const MasterOptions& o, const std::string& source) {
  std::vector<mix::io::MastercurveSet> sets = data.sets;
  if (!o.mixes.empty()) {
    std::vector<mix::io::MastercurveSet> keep;
    for (const auto& m : split_list(o.mixes)) {
      auto it = std::find_if(sets.begin(), sets.end(), [&](const mix::io::MastercurveSet& d) { return d.mix == m; });
      if (it == sets.end()) throw mix::InputError(fmt::format("{}: no rows for mix '{}'", source, m));
      keep.push_back(*it);
    }
    sets = keep;
  }
  return sets;
}

// The fitting options from the command line and the data: the model by data kind, the
// shift model and Tref defaulting for a single temperature.
mc::Options fitting_options(const MasterOptions& o, const mix::io::MastercurveTable& data, const std::vector<mix::io::MastercurveSet>& sets,
                            const std::string& source) {
  const bool creep = data.creep;
  mc::Options fo;
  fo.model = o.model.empty() ? (creep ? mc::Model::power : mc::Model::sigmoid) : mc::parse_model(o.model);
  if (mc::is_creep(fo.model) != creep)
    throw mix::InputError(fmt::format("{}: --model {} is for {} data, but the file has a {} column", source, o.model,
                                      creep ? "|E*|" : "creep", data.x_column));
  fo.unit = data.unit;
  fo.creep_time_s = o.creep_time;
  if (!(o.creep_time > 0)) throw mix::InputError("--creep-time must be positive");
  std::set<double> temps;
  for (const auto& s : sets)
    for (const auto& p : s.points) temps.insert(p.temperature_C);
  // One temperature: nothing to shift unless a model is asked for.
  fo.shift = o.shift.empty() ? (temps.size() == 1 ? mc::Shift::free : mc::Shift::polynomial) : mc::parse_shift(o.shift);
  if (o.tref) fo.tref_C = *o.tref;
  else if (temps.size() == 1) fo.tref_C = *temps.begin();
  else throw mix::InputError(fmt::format("{}: --tref is required: the data have {} test temperatures", source, temps.size()));
  return fo;
}

// The curves fitted, and the reasons of those that could not be.
struct Fitted {
  std::vector<std::pair<std::string, mc::Fit>> fits;
  std::vector<std::string> failed;
};

Fitted fit_all(const std::vector<mix::io::MastercurveSet>& sets, const mc::Options& fo) {
  // A curve the data cannot support (NumericalError) does not stop the others: the
  // rest are printed and the command then fails with exit code 3 naming it.
  Fitted out;
  auto& fits = out.fits;
  auto& failed = out.failed;
  for (const auto& s : sets) {
    try {
      fits.emplace_back(s.mix, mc::fit_master_curve(s.points, fo, s.mix));
    } catch (const mix::NumericalError& e) {
      failed.push_back(e.what());
    }
  }
  if (fits.empty()) throw mix::NumericalError(failed.size() == 1 ? failed.front() : fmt::format("no curve could be fitted: {}", fmt::join(failed, "; ")));
  return out;
}

// The parameter, statistics and shift-factor tables (and the points with --residuals)
// into `doc`; returns the curves' JSON.
nlohmann::json add_fit_tables(mix::io::Document& doc, const Fitted& fitted, const mix::io::MastercurveTable& data,
                              const MasterOptions& o) {
  const bool creep = data.creep;
  const auto& fits = fitted.fits;
  mix::io::TextTable params, stats, shifts, resid;
  params.title = "Master curve parameters";
  params.id = "parameters";
  params.header = {"mix", "parameter", "unit", "estimate", "std_error", "note"};
  stats.title = "Fit statistics (log10 modulus)";
  stats.id = "statistics";
  stats.header = {"mix", "points", "parameters", "Se", "Sy", "Se/Sy", "R2", "SSR"};
  shifts.title = creep ? fmt::format("Shift factors and S, m-value at {:g} s", o.creep_time) : "Shift factors";
  shifts.id = "shift_factors";
  shifts.header = {"mix", "temperature_C", "points", "log10_aT", "std_error"};
  if (creep) {
    for (auto h : {"stiffness_" + data.unit, std::string("se_log10"), std::string("m_value"), std::string("m_value_se")})
      shifts.header.push_back(h);
  }
  resid.title = creep ? "Reduced times and residuals" : "Reduced frequencies and residuals";
  resid.id = "points";
  resid.header = {"mix", "temperature_C", creep ? "time_s" : "frequency_Hz", "log10_aT",
                  creep ? "reduced_time_s" : "reduced_frequency_Hz", "measured_" + data.unit, "fitted_" + data.unit,
                  "residual_log10"};
  nlohmann::json jcurves = nlohmann::json::array();
  for (const auto& [mix, f] : fits) {
    nlohmann::json jc;
    jc["mix"] = mix;
    jc["n"] = f.n;
    jc["k"] = f.k;
    jc["ssr"] = json_number(f.ssr);
    jc["se_log10"] = json_number(f.se);
    jc["sy_log10"] = json_number(f.sy);
    jc["se_sy"] = json_number(f.se_sy);
    jc["r_squared"] = json_number(f.r_squared);
    jc["notes"] = f.notes;
    jc["parameters"] = nlohmann::json::array();
    for (const auto& p : f.parameters) {
      std::string note = p.fixed ? "held fixed" : p.at_bound ? "at bound" : "";
      params.rows.push_back({mix, p.name, p.unit, Cell::sig(p.value, 5), p.fixed ? Cell("-") : Cell::sig(p.std_error, 3), note});
      jc["parameters"].push_back({{"name", p.name},
                                  {"unit", p.unit},
                                  {"value", json_number(p.value)},
                                  {"std_error", json_number(p.std_error)},
                                  {"fixed", p.fixed},
                                  {"at_bound", p.at_bound}});
    }
    stats.rows.push_back({mix, Cell::integer(static_cast<long long>(f.n)), Cell::integer(static_cast<long long>(f.k)),
                          Cell::sig(f.se, 3), Cell::sig(f.sy, 3), Cell::fixed(f.se_sy, 3), Cell::fixed(f.r_squared, 4),
                          Cell::sig(f.ssr, 4)});
    jc["shift_factors"] = nlohmann::json::array();
    for (const auto& sf : f.shift_factors) {
      std::vector<Cell> row{mix, Cell::sig(sf.temperature_C, 6), Cell::integer(static_cast<long long>(sf.points)),
                            Cell::fixed(sf.log10_aT, 3), Cell::sig(sf.std_error, 3)};
      nlohmann::json js{{"temperature_C", sf.temperature_C},
                        {"points", sf.points},
                        {"log10_aT", json_number(sf.log10_aT)},
                        {"std_error", json_number(sf.std_error)}};
      if (creep) {
        row.push_back(Cell::sig(sf.stiffness, 4));
        row.push_back(Cell::sig(sf.stiffness_se_log10, 3));
        row.push_back(Cell::fixed(sf.m_value, 3));
        row.push_back(Cell::sig(sf.m_value_se, 2));
        js["stiffness"] = json_number(sf.stiffness);
        js["stiffness_se_log10"] = json_number(sf.stiffness_se_log10);
        js["m_value"] = json_number(sf.m_value);
        js["m_value_se"] = json_number(sf.m_value_se);
      }
      shifts.rows.push_back(row);
      jc["shift_factors"].push_back(js);
    }
    jc["points"] = nlohmann::json::array();
    for (const auto& p : f.points) {
      resid.rows.push_back({mix, Cell::sig(p.temperature_C, 6), Cell::sig(p.x, 6), Cell::fixed(p.log10_aT, 3),
                            Cell::sig(p.reduced_x, 4), Cell::sig(p.measured, 5), Cell::sig(p.fitted, 5),
                            Cell::fixed(p.residual_log10, 4)});
      jc["points"].push_back({{"temperature_C", p.temperature_C},
                              {creep ? "time_s" : "frequency_Hz", p.x},
                              {"log10_aT", json_number(p.log10_aT)},
                              {creep ? "reduced_time_s" : "reduced_frequency_Hz", json_number(p.reduced_x)},
                              {"measured", json_number(p.measured)},
                              {"fitted", json_number(p.fitted)},
                              {"residual_log10", json_number(p.residual_log10)}});
    }
    jc["covariance"] = mc::matrix_json(f.curve.covariance);
    for (const auto& n : f.notes) doc.notes.push_back(fmt::format("{}: {}.", mix, n));
    jcurves.push_back(jc);
  }
  stats.notes.push_back("Se = sqrt(SSR / (n - p)), Sy = SD of log10 modulus; Se/Sy <= 0.35 is a good fit (Pellinen & Witczak 2002)");
  doc.tables = {params, stats, shifts};
  if (o.residuals) doc.tables.push_back(resid);
  return jcurves;
}

void run(const MasterOptions& o) {
  (void)mix::io::figure_formats(o.figure_format);  // checked even when no figure is asked for
  if (!o.figures.empty()) mix::io::require_gnuplot("--figures");
  if (looks_like_json(o.in.file)) {
    if (o.predict.empty())
      throw mix::InputError(fmt::format("{}: a saved fit is only read with --predict T,f", o.in.file));
    run_predict_saved(o);
    return;
  }
  const auto table = load_table(o.in);
  const auto data = mix::io::mastercurve_points_from_table(table, o.in.drop_missing);
  if (data.dropped) std::cerr << fmt::format("mixtool: {}: dropped {} row(s) with missing values\n", table.source, data.dropped);
  const bool creep = data.creep;
  const auto sets = selected_sets(data, o, table.source);
  const mc::Options fo = fitting_options(o, data, sets, table.source);
  const Fitted fitted = fit_all(sets, fo);
  const auto& fits = fitted.fits;
  const auto& failed = fitted.failed;

  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool mastercurve: {} ({} in {}; {} master curve, {} shift factors, Tref = {} °C)",
                                     table.source, creep ? "creep stiffness" : "|E*|", data.unit, mc::model_name(fo.model),
                                     mc::shift_name(fo.shift), temp_text(fo.tref_C)));
  const nlohmann::json jcurves = add_fit_tables(doc, fitted, data, o);
  doc.json["source"] = table.source;
  doc.json["kind"] = creep ? "creep" : "estar";
  doc.json["model"] = std::string(mc::model_name(fo.model));
  doc.json["shift"] = std::string(mc::shift_name(fo.shift));
  doc.json["tref_C"] = fo.tref_C;
  doc.json["unit"] = data.unit;
  if (creep) doc.json["creep_time_s"] = o.creep_time;
  doc.json["curves"] = jcurves;

  std::vector<Named> named;
  for (const auto& [mix, f] : fits) named.push_back({mix, f.curve});
  if (!o.predict.empty()) add_predictions(doc, named, creep, parse_predictions(o.predict, creep));
  if (!o.save.empty()) {
    mix::io::write_file(o.save, mc::save(named));
    doc.notes.push_back(fmt::format("Fit saved to {} (evaluate with: mixtool mastercurve {} --predict T,{}).", o.save, o.save,
                                    creep ? "t" : "f"));
  }
  if (!o.figures.empty()) {
    const auto files = write_figures(fits, creep, o);
    doc.notes.push_back(fmt::format("Figures: {} files in {} (mastercurve_<mix>, shift_<mix>, mastercurve_all).",
                                    files.size(), o.figures));
    doc.json["figures"] = nlohmann::json::array();
    for (const auto& f : files) doc.json["figures"].push_back(f.string());
  }
  for (const auto& f : failed) doc.notes.push_back("Not fitted: " + f);
  emit(doc, o.out);
  if (!failed.empty())
  {
    std::vector<std::string> names;
    for (const auto& f : failed) names.push_back(f.substr(0, f.find(':')));
    throw mix::NumericalError(fmt::format("{} of {} curves could not be fitted ({}); the reasons are in the notes",
                                          failed.size(), sets.size(), fmt::join(names, ", ")));
  }
}

}  // namespace

void register_mastercurve(CLI::App& app) {
  auto o = std::make_shared<MasterOptions>();
  auto* cmd = add_table_command(
      app, "mastercurve",
      "|E*| (sigmoid, Richards) or creep-stiffness (power, polynomial, CAM) master curves by time-temperature superposition",
      o->in, o->out, [o] { run(*o); });
  cmd->add_option("--tref", o->tref, "Reference temperature, °C (log10 a_T(Tref) = 0); required with several temperatures");
  cmd->add_option("--shift", o->shift,
                  "Shift factors: free, polynomial, wlf, arrhenius or kaelble (default polynomial; free for one temperature)");
  cmd->add_option("--model", o->model,
                  "Curve: sigmoid or richards for |E*| (default sigmoid); power, polynomial or cam for creep (default power)");
  cmd->add_option("--mix", o->mixes, "Only these mixes, comma-separated (default: every mix in the file)");
  cmd->add_flag("--residuals", o->residuals, "Also print every point's reduced frequency/time, fitted value and residual");
  cmd->add_option("--figures", o->figures, "Write figures (gnuplot) into this directory");
  cmd->add_option("--figure-format", o->figure_format, "Figure formats, comma-separated: svg, png, pdf")->capture_default_str();
  cmd->add_option("--save", o->save, "Save the fitted curves to this JSON file (for --predict)");
  cmd->add_option("--predict", o->predict,
                  "Evaluate at T,f (°C, Hz; creep: T,t in s); repeatable. FILE may be a fit saved with --save")
      ->allow_extra_args(false);
  cmd->add_option("--creep-time", o->creep_time, "Creep: time of the reported stiffness and m-value, s")->capture_default_str();
}

}  // namespace mixtool
