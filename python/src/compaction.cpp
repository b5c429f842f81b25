// mix::compaction: %Gmm(N) of one specimen, the Superpave criteria, the locking point,
// the densification indices, the curve models and the gyrations to a target density,
// composed as `mixtool compaction` does for each specimen.
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "bind.hpp"
#include "mix/compaction.hpp"
#include "mix/error.hpp"

namespace mixpy {
namespace {

namespace cp = mix::compaction;
using Opt = std::optional<double>;

py::dict fit_dict(const cp::ModelFit& f) {
  py::dict d;
  d["model"] = cp::model_name(f.kind);
  d["ok"] = f.ok;
  d["message"] = f.message;
  const auto& r = f.result;
  py::list params;
  if (f.ok) {
    for (std::size_t j = 0; j < r.names.size(); ++j) {
      const auto J = static_cast<Eigen::Index>(j);
      py::dict p;
      p["name"] = r.names[j];
      p["estimate"] = num(r.p[J]);
      p["se"] = num(r.se[J]);
      p["ci_low"] = num(r.ci_low[J]);
      p["ci_high"] = num(r.ci_high[J]);
      p["at_bound"] = static_cast<bool>(r.at_bound[j]);
      params.append(p);
    }
  }
  d["parameters"] = params;
  d["rmse"] = num(r.rmse);
  d["r2"] = num(r.r2);
  d["aic"] = num(r.aic);
  d["bic"] = num(r.bic);
  d["delta_aic"] = num(f.delta_aic);
  d["akaike_weight"] = num(f.akaike_weight);
  d["n"] = r.n;
  d["dof"] = r.dof;
  d["sigma"] = num(r.sigma);
  d["correlation"] = f.ok ? matrix(r.correlation) : py::list();
  return d;
}

}  // namespace

void bind_compaction(py::module_& m) {
  m.def(
      "compaction",
      [](const std::string& id, const std::vector<double>& gyrations, const std::vector<double>& height_mm,
         const std::vector<double>& percent_gmm, Opt mass_g, double diameter_mm, Opt gmb_final, Opt gmm,
         const std::string& criteria, Opt traffic, std::optional<int> ndesign, std::optional<int> ninitial,
         std::optional<int> nmax, double tolerance, const std::vector<std::string>& models,
         const std::vector<double>& targets, const std::string& locking, double resolution_mm, double rate_mm) {
        cp::Specimen s;
        s.id = id;
        s.gyrations = gyrations;
        s.height_mm = height_mm;
        s.percent_gmm = percent_gmm;
        s.mass_g = mass_g;
        s.diameter_mm = diameter_mm;
        s.gmb_final = gmb_final;
        s.gmm = gmm;
        cp::CriteriaOptions co;
        co.table = cp::parse_criteria(criteria);
        co.traffic_esals_million = traffic;
        co.ndesign = ndesign;
        co.ninitial = ninitial;
        co.nmax = nmax;
        co.ndesign_tolerance = tolerance;
        cp::criteria_levels(co);  // validates the levels before any work
        cp::LockingOptions lo;
        lo.rule = cp::parse_locking_rule(locking);
        lo.resolution_mm = resolution_mm;
        lo.rate_mm = rate_mm;
        if (!(resolution_mm >= 0) || !std::isfinite(resolution_mm))
          throw mix::InputError(fmt::format("resolution_mm {}: not a finite number >= 0 mm (0 = detect)", resolution_mm));
        if (!(rate_mm > 0) || !std::isfinite(rate_mm))
          throw mix::InputError(fmt::format("rate_mm {}: not a finite number > 0 mm per gyration", rate_mm));
        std::vector<cp::ModelKind> kinds;
        for (const auto& name : models) {
          const auto k = cp::parse_model(name);
          if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
        }
        for (double t : targets)
          if (!(t > 0 && t < 100)) throw mix::InputError(fmt::format("target {} is not a %Gmm in (0, 100)", t));

        cp::Curve c;
        cp::Criteria k;
        cp::LockingPoint lp;
        std::vector<cp::ModelFit> fitted;
        cp::Indices idx;
        std::vector<cp::Prediction> preds;
        std::vector<std::string> pred_models;
        {
          py::gil_scoped_release unlocked;
          c = cp::compute_curve(s);
          k = cp::check_criteria(c, co);
          lp = cp::locking_point(c, lo);
          fitted = cp::fit_models(c, kinds);
          // The best by AIC extends the curve for the indices; an exact fit (AIC NaN) ranks first.
          const cp::ModelFit* best = nullptr;
          auto rank = [](const cp::ModelFit& f) { return std::isnan(f.result.aic) ? -INFINITY : f.result.aic; };
          for (const auto& f : fitted)
            if (f.ok && (!best || rank(f) < rank(*best))) best = &f;
          idx = cp::densification_indices(c, k.ninitial > 0 ? k.ninitial : 8, best);
          for (const auto& f : fitted)
            if (f.ok)
              for (double t : targets) {
                preds.push_back(cp::gyrations_for(f, t));
                auto& pr = preds.back();
                if (std::isfinite(pr.n) && pr.n > c.N.back())  // as `mixtool compaction` notes it
                  pr.note = (pr.note.empty() ? "" : pr.note + "; ") + fmt::format("beyond the data (N <= {:g})", c.N.back());
                pred_models.push_back(cp::model_name(f.kind));
              }
        }
        py::dict d;
        d["id"] = s.id;
        d["basis"] = c.basis;
        d["corrected"] = c.corrected;
        d["correction_factor"] = num(c.correction_factor);
        d["N"] = c.N;
        d["height_mm"] = nums(c.height_mm);
        d["gmb"] = nums(c.gmb);
        d["percent_gmm"] = c.percent_gmm;
        py::dict crit;
        crit["table"] = k.table;
        crit["traffic"] = k.level.traffic_text;
        crit["note"] = k.note;
        crit["ninitial"] = k.ninitial;
        crit["ndesign"] = k.ndesign;
        crit["nmax"] = k.nmax;
        crit["tolerance"] = tolerance;
        d["criteria"] = crit;
        py::list checks;
        for (const auto& ch : k.checks) {
          py::dict e;
          e["name"] = ch.name;
          e["n"] = num(ch.n);
          e["percent_gmm"] = num(ch.value);
          e["requirement"] = ch.requirement;
          e["passed"] = ch.pass ? py::object(py::bool_(*ch.pass)) : py::object(py::none());
          e["interpolated"] = ch.interpolated;
          checks.append(e);
        }
        d["checks"] = checks;
        py::dict l;
        l["rule"] = lp.rule;
        l["found"] = lp.found;
        l["n"] = num(lp.n);
        l["percent_gmm"] = num(lp.percent_gmm);
        l["resolution_mm"] = num(lp.resolution_mm);
        l["note"] = lp.note;
        d["locking_point"] = l;
        py::list fits;
        for (const auto& f : fitted) fits.append(fit_dict(f));
        d["models"] = fits;
        py::dict ix;
        ix["cdi"] = num(idx.cdi), ix["cei"] = num(idx.cei), ix["tdi"] = num(idx.tdi);
        ix["n92"] = num(idx.n92), ix["n98"] = num(idx.n98), ix["extrapolated"] = idx.extrapolated;
        ix["slope"] = num(idx.slope), ix["slope_se"] = num(idx.slope_se), ix["intercept"] = num(idx.intercept);
        ix["notes"] = idx.notes;
        d["indices"] = ix;
        py::list pr;
        for (std::size_t i = 0; i < preds.size(); ++i) {
          py::dict e;
          e["model"] = pred_models[i];
          e["target"] = preds[i].target;
          e["n"] = num(preds[i].n);
          e["se"] = num(preds[i].se);
          e["ci_low"] = num(preds[i].ci_low);
          e["ci_high"] = num(preds[i].ci_high);
          e["note"] = preds[i].note;
          pr.append(e);
        }
        d["predictions"] = pr;
        return d;
      },
      py::arg("id"), py::arg("gyrations"), py::arg("height_mm"), py::arg("percent_gmm"), py::arg("mass_g"),
      py::arg("diameter_mm"), py::arg("gmb_final"), py::arg("gmm"), py::arg("criteria"), py::arg("traffic"),
      py::arg("ndesign"), py::arg("ninitial"), py::arg("nmax"), py::arg("tolerance"), py::arg("models"),
      py::arg("targets"), py::arg("locking"), py::arg("resolution_mm"), py::arg("rate_mm"));

  // %Gmm of a fitted model at gyrations n (parameters in the model's order).
  m.def(
      "compaction_model",
      [](const std::string& model, const std::vector<double>& params, const std::vector<double>& n) {
        const auto fm = cp::make_model(cp::parse_model(model));
        if (params.size() != fm.names.size())
          throw mix::InputError(fmt::format("model {} has {} parameters, not {}", model, fm.names.size(), params.size()));
        const mix::fit::Vector p = Eigen::Map<const mix::fit::Vector>(params.data(), Eigen::Index(params.size()));
        std::vector<double> out;
        for (double x : n) out.push_back(fm.f(x, p));
        return out;
      },
      py::arg("model"), py::arg("params"), py::arg("n"));
  m.def("compaction_models", [] {
    std::vector<std::string> names;
    for (auto k : cp::all_models()) names.push_back(cp::model_name(k));
    return names;
  });
}

}  // namespace mixpy
