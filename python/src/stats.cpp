// mix::stats: one-way ANOVA (raw or summary), Welch, Brown–Forsythe, Tukey–Kramer /
// Games–Howell with the compact letter display, correlation matrices.
#include <fmt/format.h>

#include <string>

#include "bind.hpp"
#include "mix/error.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/correlation.hpp"
#include "mix/stats/tukey.hpp"

namespace mixpy {
namespace {

namespace st = mix::stats;

py::list groups_list(const std::vector<st::GroupSummary>& groups) {
  py::list out;
  for (const auto& g : groups) {
    py::dict d;
    d["name"] = g.name;
    d["n"] = g.n;
    d["mean"] = num(g.mean);
    d["sd"] = num(g.sd);
    out.append(d);
  }
  return out;
}

py::dict anova_dict(const st::AnovaTable& t) {
  py::dict d;
  d["groups"] = groups_list(t.groups);
  d["ss_between"] = num(t.ss_between);
  d["ss_within"] = num(t.ss_within);
  d["ss_total"] = num(t.ss_total);
  d["df_between"] = num(t.df_between);
  d["df_within"] = num(t.df_within);
  d["df_total"] = num(t.df_total);
  d["ms_between"] = num(t.ms_between);
  d["ms_within"] = num(t.ms_within);
  d["f"] = num(t.f);
  d["p"] = num(t.p);
  d["f_crit"] = num(t.f_crit);
  d["alpha"] = t.alpha;
  return d;
}

template <class T>
py::object test_dict(const std::optional<T>& t) {
  if (!t) return py::none();
  py::dict d;
  d["f"] = num(t->f);
  d["df1"] = num(t->df1);
  d["df2"] = num(t->df2);
  d["p"] = num(t->p);
  return d;
}

st::SdType sd_type_of(const std::string& s) {
  if (s == "sample") return st::SdType::sample;
  if (s == "population") return st::SdType::population;
  throw mix::InputError(fmt::format("sd_type must be 'sample' or 'population', not '{}'", s));
}

std::vector<st::GroupSummary> summaries(const std::vector<std::string>& names, const std::vector<std::size_t>& n,
                                        const std::vector<double>& mean, const std::vector<double>& sd) {
  if (n.size() != names.size() || mean.size() != names.size() || sd.size() != names.size())
    throw mix::InputError(fmt::format("names, n, mean and sd must have the same length (got {}, {}, {}, {})",
                                      names.size(), n.size(), mean.size(), sd.size()));
  std::vector<st::GroupSummary> g(names.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = {names[i], n[i], mean[i], sd[i]};
  return g;
}

// Welch's ANOVA where every group allows it (n >= 2, sd > 0), else None.
std::optional<st::WelchAnova> try_welch(const std::vector<st::GroupSummary>& g) {
  try {
    return st::welch_anova(g);
  } catch (const mix::Error&) {
    return std::nullopt;
  }
}

py::dict pairwise_dict(const st::PairwiseResult& r) {
  const std::size_t k = r.groups.size();
  const auto cld = st::compact_letter_display(r);
  py::dict d;
  d["method"] = r.method == st::PairwiseMethod::tukey ? "tukey" : "games-howell";
  d["alpha"] = r.alpha;
  d["groups"] = groups_list(r.groups);
  py::list pairs;
  for (const auto& p : r.pairs) {
    py::dict q;
    q["a"] = r.groups[p.a].name;
    q["b"] = r.groups[p.b].name;
    q["diff"] = num(p.diff);
    q["se"] = num(p.se);
    q["lwr"] = num(p.lwr);
    q["upr"] = num(p.upr);
    q["q"] = num(p.q);
    q["df"] = num(p.df);
    q["p_adj"] = num(p.p_adj);
    q["significant"] = p.significant;
    pairs.append(q);
  }
  d["pairs"] = pairs;
  d["mse"] = r.method == st::PairwiseMethod::tukey ? num(r.mse) : py::object(py::none());
  d["df_error"] = r.method == st::PairwiseMethod::tukey ? num(r.df_error) : py::object(py::none());
  d["q_crit"] = r.method == st::PairwiseMethod::tukey ? num(r.q_crit) : py::object(py::none());
  py::dict letters;
  for (std::size_t g = 0; g < k; ++g) letters[py::str(r.groups[g].name)] = cld.letters[g];
  d["letters"] = letters;
  d["letter_count"] = cld.letter_count;
  return d;
}

enum class Method { tukey, games_howell };
Method method_of(const std::string& s) {
  if (s == "tukey") return Method::tukey;
  if (s == "games-howell" || s == "games_howell") return Method::games_howell;
  throw mix::InputError(fmt::format("method must be 'tukey' or 'games-howell', not '{}'", s));
}

}  // namespace

void bind_stats(py::module_& m) {
  m.def(
      "anova",
      [](const std::vector<double>& values, const std::vector<std::uint32_t>& codes,
         const std::vector<std::string>& names, double alpha) {
        st::AnovaTable t;
        std::optional<st::VarianceTest> bf;
        std::optional<st::WelchAnova> w;
        {
          py::gil_scoped_release unlocked;
          t = st::one_way_anova(values, codes, names, alpha);
          try {
            bf = st::brown_forsythe(values, codes, names.size());
          } catch (const mix::Error&) {
          }
          w = try_welch(t.groups);
        }
        py::dict d = anova_dict(t);
        d["brown_forsythe"] = test_dict(bf);
        d["welch"] = test_dict(w);
        return d;
      },
      py::arg("values"), py::arg("codes"), py::arg("names"), py::arg("alpha") = 0.05);

  m.def(
      "anova_summary",
      [](const std::vector<std::string>& names, const std::vector<std::size_t>& n, const std::vector<double>& mean,
         const std::vector<double>& sd, const std::string& sd_type, double alpha) {
        const auto t = st::one_way_anova_summary(summaries(names, n, mean, sd), sd_type_of(sd_type), alpha);
        py::dict d = anova_dict(t);
        d["brown_forsythe"] = py::none();
        d["welch"] = test_dict(try_welch(t.groups));
        return d;
      },
      py::arg("names"), py::arg("n"), py::arg("mean"), py::arg("sd"), py::arg("sd_type") = "sample",
      py::arg("alpha") = 0.05);

  m.def(
      "tukey",
      [](const std::vector<double>& values, const std::vector<std::uint32_t>& codes,
         const std::vector<std::string>& names, double alpha, const std::string& method) {
        const Method how = method_of(method);
        st::PairwiseResult r;
        {
          py::gil_scoped_release unlocked;
          if (how == Method::tukey) r = st::tukey_hsd(st::one_way_anova(values, codes, names, alpha));
          else r = st::games_howell(st::summarize_groups(values, codes, names), alpha);
        }
        return pairwise_dict(r);
      },
      py::arg("values"), py::arg("codes"), py::arg("names"), py::arg("alpha") = 0.05, py::arg("method") = "tukey");

  m.def(
      "tukey_summary",
      [](const std::vector<std::string>& names, const std::vector<std::size_t>& n, const std::vector<double>& mean,
         const std::vector<double>& sd, const std::string& sd_type, double alpha, const std::string& method) {
        const Method how = method_of(method);
        const auto type = sd_type_of(sd_type);
        auto groups = summaries(names, n, mean, sd);
        if (how == Method::tukey) return pairwise_dict(st::tukey_hsd(st::one_way_anova_summary(groups, type, alpha)));
        if (type == st::SdType::population)
          for (auto& g : groups) g.sd = st::sample_sd_from_population(g.sd, g.n);
        return pairwise_dict(st::games_howell(groups, alpha));
      },
      py::arg("names"), py::arg("n"), py::arg("mean"), py::arg("sd"), py::arg("sd_type") = "sample",
      py::arg("alpha") = 0.05, py::arg("method") = "tukey");

  m.def(
      "correlation",
      [](const std::vector<std::vector<double>>& variables, const std::vector<std::string>& names,
         const std::string& method) {
        st::CorrelationMethod how;
        if (method == "pearson") how = st::CorrelationMethod::pearson;
        else if (method == "spearman") how = st::CorrelationMethod::spearman;
        else throw mix::InputError(fmt::format("method must be 'pearson' or 'spearman', not '{}'", method));
        st::CorrelationMatrix c;
        {
          py::gil_scoped_release unlocked;
          c = st::correlation_matrix(variables, names, how);
        }
        py::dict d;
        d["columns"] = c.columns;
        d["method"] = method;
        d["r"] = matrix(c.r);
        d["p"] = matrix(c.p);
        py::list n;
        for (Eigen::Index i = 0; i < c.n.rows(); ++i) {
          py::list row;
          for (Eigen::Index j = 0; j < c.n.cols(); ++j) row.append(c.n(i, j));
          n.append(row);
        }
        d["n"] = n;
        return d;
      },
      py::arg("variables"), py::arg("names"), py::arg("method") = "pearson");

  m.def("pearson_r", &st::pearson_r, py::arg("x"), py::arg("y"));
  m.def("correlation_p_value", &st::correlation_p_value, py::arg("r"), py::arg("n"));
}

}  // namespace mixpy
