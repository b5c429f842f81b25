#pragma once
// DEM in the mix-design loop (issue 23): candidate blends of the stockpiles within their
// bounds and the gradation limits (AASHTO M 323 control points or explicit ones), each
// compacted by the DEM at several binder contents with R specimens; the binder content
// at the target air voids at Ndesign interpolated, the Superpave volumetric criteria
// checked there (AASHTO M 323 / R 35), the candidates ranked with the prediction noise
// shown as ties. The steps are separate pure functions so a caller can run the DEM
// tasks anywhere (mix/tasks/runner.hpp, MPI) and resume them (mix/tasks/checkpoint.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mix/blend.hpp"
#include "mix/compaction.hpp"
#include "mix/dem/gyratory.hpp"
#include "mix/gradation.hpp"
#include "mix/tasks/runner.hpp"

namespace mix::design {

struct Request {
  std::vector<gradation::Gradation> stockpiles;
  std::vector<std::optional<double>> gsb;      // bulk specific gravity per stockpile (required)
  std::vector<blend::Bounds> bounds;           // per stockpile; empty = 0-100 %
  std::optional<double> nmas_mm;               // M 323 control points and VMA/VFA/DP limits
  std::vector<gradation::ControlPoint> limits; // explicit gradation limits (instead of M 323's)
  double gb = 1.03;                            // binder specific gravity
  std::vector<double> pb_levels_pct;           // binder contents simulated, % of mix (>= 2)
  // Effective specific gravity of the aggregate, or one measured Gmm at one Pb from which
  // Gse = (100 - Pb)/(100/Gmm - Pb/Gb) (AASHTO R 35); Gse is held for every candidate.
  std::optional<double> gse;
  std::optional<double> measured_gmm, measured_pb_pct;
  compaction::CriteriaOptions levels;          // traffic → Ninitial/Ndesign/Nmax and %Gmm limits
  double target_va_pct = 4.0;                  // air voids at Ndesign
  int candidates = 5;                          // K: the optimised blend + K-1 spread over the feasible region
  int specimens = 1;                           // R per (candidate, Pb)
  std::uint64_t seed = 1;                      // specimen r uses seed + r for every candidate (common numbers)
  std::uint64_t sample_seed = 1;               // the candidate sampler's
  double coarse_cut_mm = 2.36;                 // DEM: explicit particles are those retained on this sieve
  dem::GyratorySettings dem;                   // gyrations are set to Nmax; seed per specimen
};

// The request checked and completed: Gse, the gyration levels, the NMAS. Throws
// InputError naming the field (and stockpile).
struct Plan {
  double gse = 0;
  compaction::Criteria levels;
  double nmas_mm = 0;
  std::vector<gradation::ControlPoint> limits;
  std::vector<double> pb_levels_pct;  // ascending
};
Plan make_plan(const Request& r);

struct Candidate {
  std::string name;                     // "C1" (optimised), "C2", ...
  std::string origin;                   // "optimised", "coarsest", "finest", "space-filling"
  std::vector<double> proportions_pct;  // per stockpile
  gradation::Gradation combined;
  double gsb = 0;                       // combined bulk gravity
  double mdl_deviation_pct = 0;         // mean of (P - P_MDL) over the sieves below the maximum size
  std::optional<gradation::Bailey> bailey;
  std::optional<double> p0075_pct;
};
// "coarse" below the 0.45-power maximum density line (mean deviation < 0), else "fine".
const char* side_of_mdl(const Candidate& c);

// The optimised blend (closest to the limits' band, mix::blend) and K-1 more: the
// coarse- and fine-most feasible blends (furthest below / above the maximum density
// line) and a maximin space-filling set in proportion space, from a seeded sample of
// the bounded simplex. Every candidate meets the bounds and the limits. InputError when
// no blend does, naming the sieve the closest blend misses.
std::vector<Candidate> generate_candidates(const Request& r, const Plan& p);

// Mean deviation from the 0.45-power line over the sieves below the maximum size.
double mdl_deviation(const gradation::Gradation& g);

// One DEM run.
struct Task {
  std::size_t candidate = 0, level = 0;  // indices into candidates and Plan::pb_levels_pct
  int specimen = 0;                      // 0-based; seed = Request::seed + specimen
  std::string key;                       // "C2/pb5.5/s1": one word, names the task
};
std::vector<Task> plan_tasks(const Request& r, const Plan& p, const std::vector<Candidate>& c);
// The DEM mix of a candidate at a binder content (Gmm from Gse and Pb, R 35).
dem::MixDesign dem_mix(const Request& r, const Plan& p, const Candidate& c, double pb_pct);
// Runs one task: %Gmm at N = 1..Nmax (threads: per task, from r.dem.threads).
tasks::Output run_task(const Request& r, const Plan& p, const std::vector<Candidate>& c, const Task& t);
// A canonical text of everything that determines the tasks' outputs (for the state file).
std::string canonical_text(const Request& r, const Plan& p, const std::vector<Candidate>& c);

// ---- Evaluation --------------------------------------------------------------------
// Linear interpolation of y(x) at the first crossing of `target` by y, in ascending x
// order; nullopt when y never reaches the target within the range (no extrapolation).
struct Crossing {
  double x = 0;
  std::size_t lower = 0;  // bracket [lower, lower + 1]
  double weight = 0;      // x = x[lower] + weight (x[lower+1] - x[lower])
};
std::optional<Crossing> interpolate_crossing(const std::vector<double>& x, const std::vector<double>& y, double target);

struct Level {  // one candidate at one Pb: means (and SDs) over the specimens
  double pb_pct = 0, gmm = 0;
  double gmm_ninitial = 0, gmm_ndesign = 0, gmm_nmax = 0;  // %Gmm
  double va_pct = 0;                                       // at Ndesign
  std::optional<double> va_sd;                             // SD over specimens (R >= 2)
  double vma_pct = 0;                                      // at Ndesign
  std::vector<double> curve;                               // mean %Gmm at N = 1..Nmax
};

struct Check {
  std::string name;  // "VMA %", "VFA %", "Dust proportion", "%Gmm at Ninitial", "%Gmm at Nmax"
  double value = 0;
  std::optional<double> min, max;
  bool pass = false;
};

// Properties at the interpolated Pb (target air voids at Ndesign), hand-checkable:
// Gmm = 100/(Ps/Gse + Pb/Gb); Pba = 100 Gb (Gse - Gsb)/(Gsb Gse); Pbe = Pb - Pba Ps/100;
// VFA = 100 (VMA - Va)/VMA; DP = P0.075/Pbe (MS-2, M 323).
struct Optimum {
  double pb_pct = 0;
  std::optional<double> pb_se;  // SD of the Va means over |dVa/dPb|: the noise of the Pb
  double gmm = 0, vma_pct = 0, vfa_pct = 0, pbe_pct = 0;
  std::optional<double> dust_proportion;
  double gmm_ninitial = 0, gmm_nmax = 0;
  std::vector<Check> checks;
  bool passes = false;
};
// The Superpave checks of an optimum (VMA min, VFA range by traffic, DP range, %Gmm at
// Ninitial / Nmax maxima from the traffic level).
std::vector<Check> check_optimum(const Optimum& o, double nmas_mm, const compaction::Criteria& levels,
                                 double traffic_million_esals);
double traffic_of(const compaction::CriteriaOptions& o);  // the ESALs assumed (default 3 to <30 M: 10)

struct CandidateResult {
  Candidate candidate;
  std::vector<Level> levels;
  std::optional<Optimum> optimum;  // nullopt: the Pb range does not reach the target air voids
  std::string note;                // why not, e.g. "Va 5.1-6.3 % over Pb 4.5-5.5 %"
  int rank = 0;                    // 1 = best
  std::vector<std::string> tied_with;  // candidates whose Pb differs by less than the noise
};

struct Result {
  Plan plan;
  std::vector<CandidateResult> candidates;  // in rank order
  std::size_t tasks = 0;
};

// From the task outputs (in plan_tasks order). InputError when no candidate reaches the
// target air voids in the Pb range (names the range and the air voids found).
Result evaluate(const Request& r, const Plan& p, const std::vector<Candidate>& c, const std::vector<Task>& t,
                const std::vector<tasks::Output>& outputs);

// Ranking: candidates meeting every criterion first, then fewer failures, then the lower
// optimum Pb (binder is the costly ingredient); those without an optimum last. Two
// candidates are tied when |Pb_a - Pb_b| < 2 sqrt(se_a^2 + se_b^2).
void rank(std::vector<CandidateResult>& c);

// Everything in one call, the tasks run locally (tasks::run_local).
Result run(const Request& r, const tasks::Options& options = {});

}  // namespace mix::design
