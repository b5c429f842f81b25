// Prints the log relative errors (LRE, capped at 15) of mixtool's one-way ANOVA on
// the 11 NIST StRD ANOVA datasets: `nist-anova [DIR]` (default tests/data/nist/anova).
#include <fmt/format.h>

#include <cstdio>

#include "../tests/stats/nist_anova.hpp"
#include "mix/stats/anova.hpp"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(MIX_SOURCE_DIR) + "/tests/data/nist/anova";
  std::printf("dataset,lre_ss_between,lre_ss_within,lre_f\n");
  for (const char* name : {"SiRstv", "SmLs01", "SmLs02", "SmLs03", "AtmWtAg", "SmLs04", "SmLs05", "SmLs06", "SmLs07",
                           "SmLs08", "SmLs09"}) {
    auto ref = read_nist_anova(dir + "/" + name + ".dat", name);
    std::vector<std::size_t> rows(ref.data.rows());
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
    auto g = mix::io::group_codes(ref.data, 0, rows);
    const auto& y = ref.data.columns[1];
    auto t = mix::stats::one_way_anova(y.deviation, g.code, g.levels, 0.05, y.offset);
    std::printf("%s,%.1f,%.1f,%.1f\n", name, lre(t.ss_between, ref.ss_between), lre(t.ss_within, ref.ss_within),
                lre(t.f, ref.f));
  }
}
