#pragma once
// The tables, JSON and figures of a mix design (mix::design::Result): one builder for
// `mixtool design` and the report's `design` study (docs/design.md, Output). The ranking
// with the criteria and ties, the candidates (proportions, Bailey ratios), the
// volumetrics per binder content and the criteria checks; the 0.45-power chart of the
// candidates, Va against Pb, and the predicted curves.
#include <cstddef>
#include <string>
#include <vector>

#include "mix/design.hpp"
#include "mix/io/figure.hpp"
#include "mix/io/table.hpp"

namespace mix::report {

// How the tasks ran, for the preamble and the JSON (not part of the result's identity).
struct DesignRunInfo {
  std::string input;             // the stockpiles file as named
  std::size_t tasks_run = 0;     // run now
  std::size_t tasks_from_state = 0;
  int ranks = 1;                 // MPI ranks (1: this machine)
  int jobs = 1;                  // tasks at once on this machine
};

// Preamble (two lines), the tables design_ranking, design_candidates, design_levels,
// design_criteria, and the JSON (candidates with levels, curves and optimum; Gse, the
// gyration levels, the target, the Pb levels, task counts).
io::Document design_document(const design::Request& r, const design::Result& res, const DesignRunInfo& info);

struct DesignFigure {
  std::string name;  // design_gradations, design_pb_va, design_curves
  io::Figure figure;
};
std::vector<DesignFigure> design_figures(const design::Request& r, const design::Result& res);

}  // namespace mix::report
