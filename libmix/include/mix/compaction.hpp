#pragma once
// Gyratory compaction analysis: %Gmm(N) from specimen heights, Superpave criteria for
// the traffic level, the locking point, densification indices, curve models fitted with
// mix::fit, and the gyrations needed to reach a target density.
//
// Sources: the University of Minnesota report "Experimental and Computational
// Investigations of High-Density Asphalt Mixtures" (cited as "report"), its Tables 2.1-
// 2.3, Section 2.3 (locking point), Section 2.9 (KWW law), Equation 4.4 and Table 4.2;
// AASHTO T 312 / R 35 (Gmb correction), AASHTO M 323 (%Gmm criteria).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mix/fit.hpp"

namespace mix::compaction {

// ---- records and %Gmm(N) -------------------------------------------------------------
// One specimen: gyration counts N (whole numbers >= 1, strictly increasing) with either
// heights or %Gmm values.
struct Specimen {
  std::string id;
  std::vector<double> gyrations;
  std::vector<double> height_mm;     // heights per gyration (empty when %Gmm is given)
  std::vector<double> percent_gmm;   // %Gmm given directly (empty when heights are given)
  std::optional<double> mass_g;      // specimen mass
  double diameter_mm = 150.0;        // mould diameter
  std::optional<double> gmb_final;   // measured bulk specific gravity after compaction
  std::optional<double> gmm;         // theoretical maximum specific gravity
  // Optional, for messages: where the values came from. A problem with one value is
  // reported as "WHERE: specimen 'ID': ...", WHERE as mix::io::Table::where() gives it
  // ("runs.csv:14:3 (column 'height_mm')") or an option ("--gmm"); a problem with the
  // whole specimen as "FILE: specimen 'ID': ...". Empty strings leave the prefix out.
  struct Origin {
    std::string file;
    std::vector<std::string> gyrations, values;  // one per point; values: the heights or the %Gmm
    std::string mass_g, diameter_mm, gmb_final, gmm;
  } origin;
};

// The most gyrations anything here handles: a recorded gyration number above it is bad
// input, and a model that does not reach a density within it has no answer (no index,
// no N; a note says so). Gyratory compactors stop at a few hundred (AASHTO T 312).
inline constexpr double max_gyrations = 10000;

// The checks compute_curve makes on single values, for callers that validate values
// where they read them (the CLI's options): the problem in words ("Gmm 10 is outside
// 1-4; ..."), or nullopt when the value is acceptable. Gyration: a whole number from 1
// to max_gyrations;
// height, mass, diameter: positive and finite; %Gmm: in (0, 100]; Gmm and the measured
// Gmb: the specific-gravity range of mix::volumetrics::gravity_problem (1-4).
enum class Field { gyration, height, percent_gmm, mass, diameter, gmb_final, gmm };
std::optional<std::string> value_problem(Field field, double value);

// %Gmm(N) of one specimen. From heights (AASHTO T 312 / R 35):
//   Gmb_est(N) = mass / (pi d^2 / 4 * h(N))           (volume of a smooth cylinder)
//   C = Gmb_measured / Gmb_est(N_final)               (correction factor)
//   %Gmm(N) = 100 C Gmb_est(N) / Gmm = 100 Gmb_measured h_final / (h(N) Gmm)
// Without a measured Gmb, %Gmm is the uncorrected estimate (needs mass); with it the
// mass cancels (C needs the mass, and is NaN without it).
struct Curve {
  std::string id;
  std::vector<double> N, height_mm, percent_gmm;
  std::vector<double> gmb;            // estimated (corrected when possible) Gmb(N); empty for %Gmm input
  double correction_factor = NAN;     // C, when mass and measured Gmb are known
  bool corrected = false;             // %Gmm uses the measured final Gmb
  std::string basis;                  // how %Gmm was obtained, in words
};

// Validates and computes. InputError (naming the specimen, the gyration and, with
// Specimen::origin, the file, line and column) for: fewer than 2 gyrations, a value
// value_problem() rejects, N not strictly increasing, heights that grow with N or %Gmm
// that falls, heights without Gmm, heights without mass and without measured Gmb, a
// mass whose estimated Gmb at the final gyration is not a specific gravity (1-4: the
// mass, the diameter or the height units are wrong), and a computed %Gmm above 100 (a
// specimen denser than its voidless mixture). NumericalError for a specimen that does
// not densify (the same height or %Gmm at every gyration): it has no curve to analyse.
Curve compute_curve(const Specimen& s);

// %Gmm at gyration n: the recorded value, or interpolated linearly in log N between
// recorded gyrations; NaN outside the recorded range.
double percent_gmm_at(const Curve& c, double n);
// First N at which %Gmm reaches `level`, interpolated in log N; NaN if never reached.
double gyrations_to_reach(const Curve& c, double level);

// ---- Superpave criteria for the traffic level ------------------------------------------
enum class CriteriaTable {
  aashto,         // report Table 2.2 (AASHTO 2005, as in AASHTO R 35 / M 323) — default
  nchrp_9_9,      // report Table 2.1 (NCHRP 9-9, Brown & Buchanan 1999)
  prowell_brown,  // report Table 2.3 (Prowell & Brown 2007): Ndesign only
};

// One traffic class. ESALs in millions; the lower bound is inclusive, the upper bound
// exclusive (NaN = unbounded), as the report prints "0.3 to <3.0".
struct TrafficLevel {
  std::string traffic_text;           // as printed
  double esals_min = NAN, esals_max = NAN;
  int ninitial = 0, ndesign = 0, nmax = 0;  // 0 = the table has no such level
  double max_gmm_ninitial = NAN;      // %Gmm at Ninitial must be <= this
  double gmm_ndesign = 96.0;          // %Gmm at Ndesign target (4 % air voids)
  double max_gmm_nmax = NAN;          // %Gmm at Nmaximum must be <= this
  // Prowell & Brown only: 2-year traffic and the Ndesign for PG 76-XX or deeper mixes.
  std::string traffic_2yr_text;
  double esals_2yr_min = NAN, esals_2yr_max = NAN;
  int ndesign_pg76_or_deeper = 0;     // 0 = "NA"
};

const std::vector<TrafficLevel>& criteria_table(CriteriaTable table);
std::string criteria_name(CriteriaTable table);
CriteriaTable parse_criteria(const std::string& name);  // aashto | nchrp-9-9 | prowell-brown
// Row for a 20-year design traffic in million ESALs (InputError when < 0 or not finite).
const TrafficLevel& traffic_level(CriteriaTable table, double esals_million);

// Superpave 5 (Indiana; report Section 2.5): designed and constructed at 5 % air voids,
// i.e. 95.0 %Gmm at Ndesign (typically 30, 50 or 70 gyrations).
inline constexpr double superpave5_target_gmm = 95.0;

struct CriteriaCheck {
  std::string name;        // "%Gmm at Ninitial" ...
  double n = NAN;          // the gyration level
  double value = NAN;      // %Gmm there (NaN = not in the data)
  std::string requirement; // "<= 89.0", "= 96.0 +- 1.0"
  std::optional<bool> pass;  // empty when the value is not available
  bool interpolated = false;
};

struct CriteriaOptions {
  CriteriaTable table = CriteriaTable::aashto;
  std::optional<double> traffic_esals_million;  // selects the row (default 3 to <30 M for AASHTO)
  std::optional<int> ndesign, ninitial, nmax;   // override the table's levels
  double ndesign_tolerance = 1.0;               // |%Gmm(Ndes) - target| allowed
};

struct Criteria {
  TrafficLevel level;
  std::string table;                  // criteria_name()
  std::string note;                   // e.g. the traffic level assumed
  int ninitial = 0, ndesign = 0, nmax = 0;
  std::vector<CriteriaCheck> checks;  // Ninitial, Ndesign, Nmax (those defined), Superpave 5
};

// The table row and the gyration levels the options select (overrides applied), with
// no checks. InputError when the tolerance is not a finite number >= 0, a level given
// is < 1, or the levels are not 1 <= Ninitial < Ndesign <= Nmaximum (AASHTO R 35; a
// level the table does not have, as Prowell & Brown's Ninitial, is left out).
Criteria criteria_levels(const CriteriaOptions& options = {});
// criteria_levels() and the checks of the curve at those levels.
Criteria check_criteria(const Curve& c, const CriteriaOptions& options = {});

// ---- locking point ---------------------------------------------------------------------
enum class LockingRule {
  pine,          // report Section 2.3 (Pine 1997; Vavrik & Carpenter 1998): "the first gyration
                 // in the first occurrence of three gyrations of the same height preceded by
                 // two sets of two gyrations with the same height" (the "2-2-3" rule), read as
                 // at least: a run of three or more equal heights immediately preceded by two
                 // runs of two or more (a run of three contains a set of two). On heights
                 // whose runs are 2 @ N49, 3 @ N51, 2 @ N54, 3 @ N56: N = 56.
  pine_strict,   // the same with each set of two exactly two equal heights: no locking
                 // point on the curve above.
  three_equal,   // the first gyration of the first run of three equal heights
  two_equal,     // the first gyration of the first run of two equal heights
  rate,          // the first gyration after which the height decreases by less than
                 // rate_mm per gyration (e.g. 0.05 mm)
};
std::string locking_rule_name(LockingRule rule);
LockingRule parse_locking_rule(const std::string& name);  // pine | pine-strict | three | two | rate

struct LockingOptions {
  LockingRule rule = LockingRule::pine;
  // Heights are compared after rounding to this resolution; 0 = detect it from the data
  // (the coarsest of 0.001, 0.01, 0.1, 1 mm of which every height is a multiple).
  double resolution_mm = 0.0;
  double rate_mm = 0.05;
};

struct LockingPoint {
  bool found = false;
  double n = NAN;              // gyration
  double percent_gmm = NAN;    // %Gmm at the locking point
  double resolution_mm = NAN;  // resolution used
  std::string rule;
  std::string note;            // why none was found
};

// Patterns are matched only on consecutive gyrations (N, N+1, ...); heights are needed.
LockingPoint locking_point(const Curve& c, const LockingOptions& options = {});
double detect_resolution(const std::vector<double>& heights_mm);

// ---- compaction slope --------------------------------------------------------------------
// Least squares of %Gmm on log10 N (the compaction slope, %Gmm per log10 N) with the
// slope's SE (NaN below three points). InputError for fewer than two points, lengths that
// differ, N ≤ 0 or all N equal.
struct CompactionSlope {
  double slope = NAN, slope_se = NAN, intercept = NAN;  // %Gmm = intercept + slope log10 N
};
CompactionSlope compaction_slope(const std::vector<double>& n, const std::vector<double>& percent_gmm);

// ---- densification indices -------------------------------------------------------------
// Areas under the %Gmm–N curve (linear N, trapezoids on the recorded points, the ends
// interpolated in log N), above the horizontal line through the curve's value at the
// start of the interval:
//   CDI (construction densification index, Bahia et al. 1998): from Ninitial to 92 %Gmm
//   CEI (compaction energy index, Mahmoud & Bahia 2004):       from N = 8 to 92 %Gmm
//   TDI (traffic densification index, Bahia et al. 1998):      from 92 to 98 %Gmm
// An index whose end level is not reached within the data is NaN (with a note) unless a
// fitted model is given to extend the curve: the model sampled at every gyration, as
// long as it reaches the level within max_gyrations (else NaN, and n92/n98 too, with a
// note saying so).
struct Indices {
  double cdi = NAN, cei = NAN, tdi = NAN;
  double n92 = NAN, n98 = NAN;
  bool extrapolated = false;          // the model extended the curve
  std::vector<std::string> notes;
  // Slope of %Gmm against log10 N (least squares over all points) with its SE.
  double slope = NAN, slope_se = NAN, intercept = NAN;
};

struct ModelFit;  // below
Indices densification_indices(const Curve& c, int ninitial = 8, const ModelFit* extend = nullptr);

// ---- curve models ------------------------------------------------------------------------
enum class ModelKind {
  eq44,       // report Eq. 4.4: %Gmm = 100 [1 - (1 - phi0) / (1 + B ln(1 + N/tau0))]
  loglinear,  // %Gmm = a + k log10 N
  kww,        // report Section 2.9 (Kohlrausch-Williams-Watts):
              //   %Gmm = eta_inf - (eta_inf - eta0) exp(-(N/tau)^delta)
  invlog,     // Knight et al. (1995) inverse-logarithmic law with free final density:
              //   %Gmm = rho_inf - (rho_inf - rho0) / (1 + B ln(1 + N/tau))
};
std::string model_name(ModelKind kind);
ModelKind parse_model(const std::string& name);  // eq44 | loglinear | kww | invlog
const std::vector<ModelKind>& all_models();

// Report Eq. 4.4, the one implementation (the eq44 model, the DEM's calibration target):
// %Gmm(N) = 100 [1 - (1 - phi0) / (1 + B ln(1 + N/tau0))], phi0 a fraction, N in gyrations.
double eq44_percent_gmm(double n, double phi0, double b, double tau0);

// mix::fit model of a kind (parameters in %Gmm units; phi0 of Eq. 4.4 as a fraction).
fit::Model make_model(ModelKind kind);

struct ModelFit {
  ModelKind kind = ModelKind::eq44;
  bool ok = false;
  std::string message;      // failure reason when !ok; a note when ok (an exact fit)
  fit::Result result;
  fit::Model model;
  double delta_aic = NAN, akaike_weight = NAN;
  double predict(double n) const { return model.f(n, result.p); }
};

// Fits one model (several starts; bounds keep the parameters physical). A failed fit
// comes back with ok = false and the reason (never a silently wrong curve); so does a
// fit whose statistics are not numbers (a flat curve). An exact fit (zero residuals)
// is ok, with NaN AIC/BIC and a note in message.
ModelFit fit_model(const Curve& c, ModelKind kind, const fit::Options& options = {});
// Fits the models and fills delta_aic and the Akaike weights over those that succeeded.
std::vector<ModelFit> fit_models(const Curve& c, const std::vector<ModelKind>& kinds,
                                 const fit::Options& options = {});

// Gyrations for a fitted model to reach target %Gmm, with delta-method uncertainty on
// ln N; the interval is exp(ln N +- t se_lnN). NaN (with a note) when the model never
// reaches it, or only beyond max_gyrations; an upper limit beyond it is NaN (noted).
struct Prediction {
  double target = NAN, n = NAN, se = NAN, ci_low = NAN, ci_high = NAN;
  std::string note;
};
Prediction gyrations_for(const ModelFit& m, double target_percent_gmm);
// Closed-form inverse of a model: N with f(N, p) = target, NaN if unreachable.
double inverse(ModelKind kind, const fit::Vector& p, double target_percent_gmm);

}  // namespace mix::compaction
