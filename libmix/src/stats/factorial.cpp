#include "mix/stats/factorial.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"

namespace mix::stats {
namespace {

// Neumaier's compensated sum (as in anova.cpp): residual sums of squares of nearly
// exact fits need it.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    const double t = s + x;
    c += std::fabs(s) >= std::fabs(x) ? (s - t) + x : (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

struct Fit {
  double rss = 0;
  Eigen::Index rank = 0;
  Eigen::VectorXd fitted;
};

// Least squares of y on X by column-pivoted QR, refined once on the residual.
Fit least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  Fit f;
  if (x.cols() == 0) {
    Sum s;
    for (Eigen::Index i = 0; i < y.size(); ++i) s.add(y[i] * y[i]);
    f.rss = s.value();
    f.fitted = Eigen::VectorXd::Zero(y.size());
    return f;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-10);
  Eigen::VectorXd b = qr.solve(y);
  Eigen::VectorXd r = y - x * b;
  b += qr.solve(r);
  f.fitted = x * b;
  r = y - f.fitted;
  Sum s;
  for (Eigen::Index i = 0; i < r.size(); ++i) s.add(r[i] * r[i]);
  f.rss = s.value();
  f.rank = qr.rank();
  return f;
}

// The design: intercept and each term's block of contr.sum columns.
struct Design {
  std::size_t n = 0;
  std::vector<std::vector<std::size_t>> terms;      // factor indices, R's order
  std::vector<Eigen::MatrixXd> blocks;              // one per term
};

Eigen::MatrixXd term_block(const std::vector<Factor>& factors, const std::vector<std::size_t>& term, std::size_t n) {
  // contr.sum: level j < L-1 -> unit vector e_j; the last level -> all -1; a term's
  // columns are the products of its factors' columns.
  Eigen::MatrixXd block = Eigen::MatrixXd::Ones(Eigen::Index(n), 1);
  for (auto f : term) {
    const auto& fac = factors[f];
    const Eigen::Index l = Eigen::Index(fac.levels.size()) - 1;
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(Eigen::Index(n), l);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Index lev = fac.code[i];
      if (lev == l) c.row(Eigen::Index(i)).setConstant(-1.0);
      else c(Eigen::Index(i), lev) = 1.0;
    }
    Eigen::MatrixXd next(Eigen::Index(n), block.cols() * l);
    for (Eigen::Index a = 0; a < block.cols(); ++a)
      for (Eigen::Index b = 0; b < l; ++b) next.col(a * l + b) = block.col(a).cwiseProduct(c.col(b));
    block = std::move(next);
  }
  return block;
}

Eigen::MatrixXd model_matrix(const Design& d, bool intercept, const std::vector<std::size_t>& which) {
  Eigen::Index cols = intercept ? 1 : 0;
  for (auto t : which) cols += d.blocks[t].cols();
  Eigen::MatrixXd x(Eigen::Index(d.n), cols);
  Eigen::Index c = 0;
  if (intercept) x.col(c++).setOnes();
  for (auto t : which) {
    x.middleCols(c, d.blocks[t].cols()) = d.blocks[t];
    c += d.blocks[t].cols();
  }
  return x;
}

bool contains(const std::vector<std::size_t>& big, const std::vector<std::size_t>& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

}  // namespace

std::string ss_type_name(SsType t) { return t == SsType::type1 ? "I" : t == SsType::type2 ? "II" : "III"; }

FactorialAnova factorial_anova(std::span<const double> values, const std::vector<Factor>& factors,
                               const FactorialOptions& options, double offset) {
  if (!(options.alpha > 0 && options.alpha < 1))
    throw InputError(fmt::format("significance level alpha must be between 0 and 1, not {}", options.alpha));
  if (factors.size() < 2)
    throw InputError(fmt::format("a factorial ANOVA needs at least 2 factors, got {}", factors.size()));
  if (factors.size() > 8) throw InputError(fmt::format("a factorial ANOVA supports at most 8 factors, got {}", factors.size()));
  const std::size_t n = values.size();
  for (const auto& f : factors) {
    if (f.code.size() != n)
      throw InputError(fmt::format("factor '{}': {} codes for {} observations", f.name, f.code.size(), n));
    if (f.levels.size() < 2)
      throw InputError(fmt::format("factor '{}' has {} level(s); a factor needs at least 2", f.name, f.levels.size()));
    for (auto c : f.code)
      if (c >= f.levels.size()) throw InputError(fmt::format("factor '{}': level code out of range", f.name));
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(values[i])) throw InputError(fmt::format("observation {} is not a finite number", i + 1));

  FactorialAnova out;
  out.type = options.type;
  out.alpha = options.alpha;
  out.n = n;
  for (const auto& f : factors) out.factors.push_back(f.name);

  // Cells: counts per combination of levels.
  std::map<std::vector<std::uint32_t>, std::size_t> cells;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> key;
    for (const auto& f : factors) key.push_back(f.code[i]);
    ++cells[key];
  }
  double all_cells = 1;
  for (const auto& f : factors) all_cells *= double(f.levels.size());
  out.empty_cells = std::size_t(all_cells - double(cells.size()));
  out.balanced = out.empty_cells == 0 &&
                 std::all_of(cells.begin(), cells.end(), [&](const auto& c) { return c.second == cells.begin()->second; });

  // Terms in R's order: by order, then lexicographically by factor index.
  Design d;
  d.n = n;
  const std::size_t k = factors.size();
  const std::size_t max_order = options.interactions ? k : 1;
  for (std::size_t order = 1; order <= max_order; ++order) {
    std::vector<bool> pick(k, false);
    std::fill(pick.begin(), pick.begin() + std::ptrdiff_t(order), true);
    do {
      std::vector<std::size_t> t;
      for (std::size_t f = 0; f < k; ++f)
        if (pick[f]) t.push_back(f);
      d.terms.push_back(t);
    } while (std::prev_permutation(pick.begin(), pick.end()));
  }
  for (const auto& t : d.terms) d.blocks.push_back(term_block(factors, t, n));

  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) y[Eigen::Index(i)] = values[i];
  std::vector<std::size_t> all(d.terms.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = t;
  const Fit full = least_squares(model_matrix(d, true, all), y);
  out.df_residual = double(Eigen::Index(n) - full.rank);
  out.ss_residual = full.rss;
  if (!(out.df_residual >= 1))
    throw InputError(fmt::format("the {} model has no residual degrees of freedom ({} observations, {} parameters): "
                                 "it needs replicates{}",
                                 options.interactions ? "full factorial" : "additive", n, full.rank,
                                 options.interactions ? ", or the additive model without interactions" : ""));
  out.ms_residual = out.ss_residual / out.df_residual;
  if (!(out.ms_residual > 0))
    throw InputError("zero residual variance: the model fits every observation exactly; check for duplicated or "
                     "constant data");
  Eigen::Index full_cols = 1;
  for (const auto& b : d.blocks) full_cols += b.cols();
  if (options.type == SsType::type3 && full.rank < full_cols)
    throw InputError(fmt::format("Type III sums of squares: {} empty cell(s) leave aliased coefficients (as "
                                 "car::Anova refuses); use Type I or II, or the additive model",
                                 out.empty_cells));

  auto name_of = [&](const std::vector<std::size_t>& t) {
    std::vector<std::string> parts;
    for (auto f : t) parts.push_back(factors[f].name);
    return fmt::format("{}", fmt::join(parts, ":"));
  };
  auto finish = [&](FactorialTerm& term, const Fit& reduced, const Fit& bigger) {
    term.df = double(bigger.rank - reduced.rank);
    term.ss = std::max(0.0, reduced.rss - bigger.rss);
    term.ms = term.df > 0 ? term.ss / term.df : 0.0;
    term.f = term.ms / out.ms_residual;
    term.p = term.df > 0 ? fisher_f_upper(term.f, term.df, out.df_residual) : 1.0;
  };

  if (options.type == SsType::type3) {
    // The intercept on the raw scale: the model without it fitted to offset + y.
    FactorialTerm icpt;
    icpt.name = "(Intercept)";
    const Eigen::VectorXd raw = y.array() + offset;
    const Fit without = least_squares(model_matrix(d, false, all), raw);
    Fit with = full;
    {
      Eigen::VectorXd r = y - full.fitted;  // same residuals on either scale
      Sum s;
      for (Eigen::Index i = 0; i < r.size(); ++i) s.add(r[i] * r[i]);
      with.rss = s.value();
    }
    finish(icpt, without, with);
    out.terms.push_back(icpt);
  }
  std::vector<std::size_t> previous;  // Type I: the terms before this one
  Fit before = options.type == SsType::type1 ? least_squares(model_matrix(d, true, {}), y) : Fit{};
  for (std::size_t t = 0; t < d.terms.size(); ++t) {
    FactorialTerm term;
    term.name = name_of(d.terms[t]);
    term.factors = d.terms[t];
    if (options.type == SsType::type1) {
      previous.push_back(t);
      const Fit after = t + 1 == d.terms.size() ? full : least_squares(model_matrix(d, true, previous), y);
      finish(term, before, after);
      before = after;
    } else if (options.type == SsType::type2) {
      // Every term that does not contain this one (its higher-order relatives left out).
      std::vector<std::size_t> others;
      for (std::size_t s = 0; s < d.terms.size(); ++s)
        if (s != t && !contains(d.terms[s], d.terms[t])) others.push_back(s);
      const Fit reduced = least_squares(model_matrix(d, true, others), y);
      others.push_back(t);
      const Fit bigger = others.size() == d.terms.size() ? full : least_squares(model_matrix(d, true, others), y);
      finish(term, reduced, bigger);
    } else {
      std::vector<std::size_t> others;
      for (std::size_t s = 0; s < d.terms.size(); ++s)
        if (s != t) others.push_back(s);
      finish(term, least_squares(model_matrix(d, true, others), y), full);
    }
    out.terms.push_back(term);
  }
  out.fitted.resize(n);
  out.residuals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.fitted[i] = offset + full.fitted[Eigen::Index(i)];
    out.residuals[i] = values[i] - full.fitted[Eigen::Index(i)];
  }
  return out;
}

std::vector<SimpleEffect> simple_effects_tukey(std::span<const double> values, const std::vector<Factor>& factors,
                                               std::size_t of, std::size_t at, const FactorialAnova& model,
                                               double offset, int decimals) {
  if (of >= factors.size() || at >= factors.size() || of == at)
    throw InputError("simple effects: 'of' and 'at' must name two different factors");
  std::vector<SimpleEffect> out;
  const auto& fo = factors[of];
  const auto& fa = factors[at];
  for (std::uint32_t lev = 0; lev < fa.levels.size(); ++lev) {
    std::vector<double> v;
    std::vector<std::uint32_t> g;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (fa.code[i] == lev) {
        v.push_back(values[i]);
        g.push_back(fo.code[i]);
      }
    // Only the levels of `of` present at this level of `at`.
    std::vector<std::uint32_t> remap(fo.levels.size(), UINT32_MAX);
    std::vector<std::string> names;
    for (auto& c : g) {
      if (remap[c] == UINT32_MAX) {
        remap[c] = std::uint32_t(names.size());
        names.push_back(fo.levels[c]);
      }
      c = remap[c];
    }
    // Levels in the factor's order, not by appearance.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> order;  // (factor level, local)
    for (std::uint32_t c = 0; c < fo.levels.size(); ++c)
      if (remap[c] != UINT32_MAX) order.emplace_back(c, remap[c]);
    std::vector<std::uint32_t> local_to_sorted(names.size());
    std::vector<std::string> sorted;
    for (std::size_t s = 0; s < order.size(); ++s) {
      local_to_sorted[order[s].second] = std::uint32_t(s);
      sorted.push_back(fo.levels[order[s].first]);
    }
    for (auto& c : g) c = local_to_sorted[c];
    SimpleEffect e;
    e.at_factor = fa.name;
    e.at_level = fa.levels[lev];
    e.of_factor = fo.name;
    if (sorted.size() < 2) continue;
    const auto groups = summarize_groups(v, g, sorted, offset, decimals);
    e.tukey = tukey_hsd(groups, model.ms_residual, model.df_residual, model.alpha);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace mix::stats
