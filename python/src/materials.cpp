// mix::volumetrics (one specimen), mix::gradation (properties of one gradation) and
// mix::blend (combined gradations and optimal proportions).
#include <fmt/format.h>

#include <string>
#include <tuple>

#include "bind.hpp"
#include "mix/blend.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/volumetrics.hpp"

namespace mixpy {
namespace {

namespace vol = mix::volumetrics;
namespace gr = mix::gradation;
namespace bl = mix::blend;

using Opt = std::optional<double>;

py::dict volumetrics_dict(const vol::Volumetrics& v, const std::vector<vol::Criterion>& criteria) {
  py::dict d, origins;
  d["name"] = v.name;
  const std::pair<const char*, const vol::Quantity vol::Volumetrics::*> fields[] = {
      {"gmm", &vol::Volumetrics::gmm},         {"gmb", &vol::Volumetrics::gmb},
      {"gb", &vol::Volumetrics::gb},           {"pb_pct", &vol::Volumetrics::pb_pct},
      {"ps_pct", &vol::Volumetrics::ps_pct},   {"gsb", &vol::Volumetrics::gsb},
      {"gse", &vol::Volumetrics::gse},         {"pba_pct", &vol::Volumetrics::pba_pct},
      {"pbe_pct", &vol::Volumetrics::pbe_pct}, {"va_pct", &vol::Volumetrics::va_pct},
      {"vma_pct", &vol::Volumetrics::vma_pct}, {"vfa_pct", &vol::Volumetrics::vfa_pct},
      {"percent_gmm", &vol::Volumetrics::percent_gmm}, {"p0075_pct", &vol::Volumetrics::p0075_pct},
      {"dust_proportion", &vol::Volumetrics::dust_proportion}};
  for (const auto& [key, member] : fields) {
    const auto& q = v.*member;
    d[key] = q.known() ? num(q.value) : py::object(py::none());
    origins[key] = vol::origin_name(q.origin);
  }
  d["origins"] = origins;
  d["gse_from_gmm"] = num(v.gse_from_gmm);
  py::list disc;
  for (const auto& x : v.discrepancies) {
    py::dict e;
    e["field"] = x.field;
    e["given"] = num(x.given);
    e["computed"] = num(x.computed);
    e["basis"] = x.basis;
    disc.append(e);
  }
  d["discrepancies"] = disc;
  py::list crit;
  for (const auto& c : criteria) {
    py::dict e;
    e["name"] = c.name;
    e["value"] = num(c.value);
    e["min"] = num(c.min);
    e["max"] = num(c.max);
    e["passed"] = c.pass;
    crit.append(e);
  }
  d["criteria"] = crit;
  return d;
}

py::list control_list(const std::vector<gr::ControlCheck>& checks) {
  py::list out;
  for (const auto& c : checks) {
    py::dict e;
    e["size_mm"] = c.point.size_mm;
    e["min_pct"] = num(c.point.min_pct);
    e["max_pct"] = num(c.point.max_pct);
    e["passing_pct"] = num(c.passing);
    e["passed"] = c.pass;
    out.append(e);
  }
  return out;
}

// A stockpile or target from Python: (name, sizes, passing).
using GradationIn = std::tuple<std::string, std::vector<double>, std::vector<double>>;
gr::Gradation to_gradation(const GradationIn& g) {
  return gr::make_gradation(std::get<0>(g), std::get<1>(g), std::get<2>(g));
}

}  // namespace

void bind_materials(py::module_& m) {
  m.def(
      "volumetrics",
      [](const std::string& name, Opt gmm, Opt gmb, Opt gb, Opt pb_pct, Opt gsb, Opt gse, Opt p0075_pct, Opt ps_pct,
         Opt pba_pct, Opt pbe_pct, Opt va_pct, Opt vma_pct, Opt vfa_pct, bool gse_from_gmm_first, Opt nmas_mm,
         Opt traffic_million_esals) {
        vol::SpecimenInput in;
        in.name = name;
        in.gmm = gmm, in.gmb = gmb, in.gb = gb, in.pb_pct = pb_pct, in.gsb = gsb, in.gse = gse;
        in.p0075_pct = p0075_pct, in.ps_pct = ps_pct, in.pba_pct = pba_pct, in.pbe_pct = pbe_pct;
        in.va_pct = va_pct, in.vma_pct = vma_pct, in.vfa_pct = vfa_pct;
        in.gse_from_gmm_first = gse_from_gmm_first;
        const auto v = vol::analyse(in);
        return volumetrics_dict(v, vol::check_criteria(v, nmas_mm, traffic_million_esals));
      },
      py::arg("name"), py::arg("gmm"), py::arg("gmb"), py::arg("gb"), py::arg("pb_pct"), py::arg("gsb"),
      py::arg("gse"), py::arg("p0075_pct"), py::arg("ps_pct"), py::arg("pba_pct"), py::arg("pbe_pct"),
      py::arg("va_pct"), py::arg("vma_pct"), py::arg("vfa_pct"), py::arg("gse_from_gmm_first"), py::arg("nmas_mm"),
      py::arg("traffic_million_esals"));

  m.def(
      "gradation",
      [](const std::string& name, const std::vector<double>& size_mm, const std::vector<double>& passing,
         Opt nmas_mm, Opt nmps_mm, Opt pbe_pct, Opt pb_pct, Opt gb) {
        if (nmas_mm) gr::control_points(*nmas_mm);  // validates the NMAS
        if (nmps_mm) gr::check_bailey_nmps(*nmps_mm);
        if (pbe_pct && !gb) throw mix::InputError("pbe_pct needs gb (binder specific gravity) for the film thickness");
        const auto g = gr::make_gradation(name, size_mm, passing);
        py::list notes;
        // A property the gradation does not allow becomes None and a note (as the CLI does).
        auto attempt = [&](const char* what, auto f) -> std::optional<decltype(f())> {
          try {
            return f();
          } catch (const mix::InputError& e) {
            notes.append(fmt::format("{}: {} not computed: {}", g.name, what, e.what()));
            return std::nullopt;
          }
        };
        py::dict d;
        d["name"] = g.name;
        d["size_mm"] = g.size_mm;
        d["percent_passing"] = g.percent_passing;
        const auto nmas = attempt("NMAS", [&] { return gr::nominal_maximum_size(g); });
        d["nmas_mm"] = num(nmas);
        d["maximum_size_mm"] = num(attempt("maximum size", [&] { return gr::maximum_size(g); }));
        d["nmps_mm"] = num(attempt("NMPS", [&] { return gr::nominal_maximum_particle_size(g); }));
        const double control_nmas = nmas_mm ? *nmas_mm : nmas.value_or(0.0);
        std::vector<gr::ControlCheck> control;
        if (control_nmas > 0.0)
          if (auto c = attempt("control points", [&] { return gr::check_control_points(g, control_nmas); })) control = *c;
        d["control_nmas_mm"] = control_nmas > 0.0 ? num(control_nmas) : py::object(py::none());
        d["control_points"] = control_list(control);
        d["control_points_pass"] = control.empty() ? py::object(py::none()) : py::bool_(gr::all_pass(control));
        const auto b = attempt("Bailey ratios", [&] { return gr::bailey_ratios(g, nmps_mm); });
        if (b) {
          py::dict e;
          e["nmps_mm"] = b->nmps_mm, e["half_sieve_mm"] = b->half_sieve_mm, e["pcs_mm"] = b->pcs_mm;
          e["scs_mm"] = b->scs_mm, e["tcs_mm"] = b->tcs_mm;
          e["ca_ratio"] = num(b->ca_ratio), e["fac_ratio"] = num(b->fac_ratio), e["faf_ratio"] = num(b->faf_ratio);
          d["bailey"] = e;
        } else {
          d["bailey"] = py::none();
        }
        d["fineness_modulus"] = num(attempt("fineness modulus", [&] { return gr::fineness_modulus(g); }));
        const auto sa = attempt("surface area", [&] { return gr::surface_area(g); });
        d["surface_area_m2_per_kg"] = num(sa);
        d["p0075_pct"] = num(gr::passing_at(g, 0.075));
        Opt film;
        if (pbe_pct && sa) film = gr::film_thickness_um(*pbe_pct, *gb, *sa, pb_pct ? 100.0 - *pb_pct : 100.0 - *pbe_pct);
        d["film_thickness_um"] = num(film);
        d["notes"] = notes;
        return d;
      },
      py::arg("name"), py::arg("size_mm"), py::arg("percent_passing"), py::arg("nmas_mm"), py::arg("nmps_mm"),
      py::arg("pbe_pct"), py::arg("pb_pct"), py::arg("gb"));

  m.def(
      "passing_at",
      [](const std::vector<double>& size_mm, const std::vector<double>& passing, double at_mm) {
        return num(gr::passing_at(gr::make_gradation("gradation", size_mm, passing), at_mm));
      },
      py::arg("size_mm"), py::arg("percent_passing"), py::arg("at_mm"));
  m.def("max_density_passing", &gr::max_density_passing, py::arg("size_mm"), py::arg("maximum_size_mm"));
  m.def("parse_sieve", [](const std::string& s) { return gr::parse_sieve(s); }, py::arg("text"));

  // stockpiles: (name, sizes, passing); target: (name, sizes, passing) with per-sieve
  // weights, or band_nmas_mm for the M 323 band; proportions given = evaluate them.
  m.def(
      "blend",
      [](const std::vector<GradationIn>& stockpiles, std::optional<GradationIn> target,
         const std::vector<double>& target_weights, Opt band_nmas_mm,
         const std::vector<std::pair<double, double>>& bounds_pct, std::optional<std::vector<double>> proportions,
         Opt nmas_mm) {
        if (stockpiles.empty()) throw mix::InputError("blend: no stockpiles");
        std::vector<gr::Gradation> piles;
        for (const auto& s : stockpiles) piles.push_back(to_gradation(s));
        std::vector<bl::Target> targets;
        if (target && band_nmas_mm) throw mix::InputError("blend: target and band are alternatives; give one");
        if (target) targets = bl::point_targets(to_gradation(*target), target_weights);
        else if (band_nmas_mm) targets = bl::band_targets(*band_nmas_mm);
        if (targets.empty() && !proportions)
          throw mix::InputError("blend: give proportions to check a blend, or a target / band to optimise one");
        std::vector<bl::Bounds> bounds;
        for (const auto& [lo, hi] : bounds_pct) bounds.push_back({lo, hi});
        bl::Result r;
        {
          py::gil_scoped_release unlocked;
          r = proportions ? bl::evaluate(piles, targets, *proportions) : bl::optimise(piles, targets, bounds);
        }
        py::dict d;
        py::list names;
        for (const auto& g : piles) names.append(g.name);
        d["stockpiles"] = names;
        d["proportions_pct"] = r.proportions_pct;
        d["size_mm"] = r.combined.size_mm;
        d["percent_passing"] = r.combined.percent_passing;
        d["weighted_sse"] = targets.empty() ? py::object(py::none()) : num(r.weighted_sse);
        d["iterations"] = proportions ? py::object(py::none()) : py::int_(r.iterations);
        d["unused_sieves_mm"] = r.unused_sieves_mm;
        // Control points: nmas_mm, else the NMAS of the combined gradation.
        Opt nmas = nmas_mm;
        if (!nmas) {
          try {
            nmas = gr::nominal_maximum_size(r.combined);
          } catch (const mix::InputError&) {
          }
        }
        std::vector<gr::ControlCheck> control;
        if (nmas) control = gr::check_control_points(r.combined, *nmas);
        d["control_nmas_mm"] = num(nmas);
        d["control_points"] = control_list(control);
        d["control_points_pass"] = control.empty() ? py::object(py::none()) : py::bool_(gr::all_pass(control));
        return d;
      },
      py::arg("stockpiles"), py::arg("target"), py::arg("target_weights"), py::arg("band_nmas_mm"),
      py::arg("bounds_pct"), py::arg("proportions"), py::arg("nmas_mm"));

  m.def("combined_specific_gravity", &vol::combined_specific_gravity, py::arg("proportions_pct"),
        py::arg("gravities"));
}

}  // namespace mixpy
