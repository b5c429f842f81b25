#pragma once
// Adjusting a family of p-values for multiple testing, as R's p.adjust: Bonferroni
// (p m) and Holm's (1979) step-down (p_(i) (m - i + 1), running maximum), both capped at 1.
#include <string>
#include <vector>

namespace mix::stats {

enum class PAdjust { none, bonferroni, holm };

// The adjusted p-values in the input's order. NaN entries are left out of the family
// (as R's p.adjust with n = number of non-NaN p) and stay NaN.
std::vector<double> p_adjust(const std::vector<double>& p, PAdjust method);

// "none", "bonferroni", "holm"; InputError naming `what` for anything else.
PAdjust parse_p_adjust(const std::string& name, const std::string& what = "p-value adjustment");
std::string p_adjust_name(PAdjust method);

}  // namespace mix::stats
