#pragma once
// Aggregate gradations: sieves, % passing, the Superpave sizes (AASHTO M 323 /
// R 35), the 0.45-power maximum density line, M 323 control points, the Bailey
// method ratios (Vavrik et al. 2002, TRB Circular E-C044), fineness modulus
// (ASTM C125) and the Hveem surface-area factors with the film thickness they give
// (Asphalt Institute MS-2). Sizes are sieve openings in mm; passing is cumulative %.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mix::gradation {

struct StandardSieve {
  double size_mm;
  const char* name;   // US designation, e.g. "3/4\"" or "#200"
};
// 63 mm down to 0.075 mm, largest first (ASTM E11 / AASHTO M 92 openings).
const std::vector<StandardSieve>& standard_sieves();

// Accepts "12.5", "12.5mm", "12.5 mm", "3/4\"", "3/4in", "3/4 in", "1-1/2\"", "#4",
// "No. 4", "No.200", "4.75mm", "600um"/"600 µm". Throws InputError otherwise.
double parse_sieve(std::string_view text);
// The US designation of a standard sieve ("#4", "1/2\""), or "<size> mm".
std::string sieve_label(double size_mm);

// Whether two sieve openings (mm) are the same sieve: equal within 1e-6 relative (and
// 1e-6 mm below 1 mm), so that 0.075 read from "#200" and from "0.075" match. The one
// sieve-equality test of the library and the CLI.
bool same_sieve(double a_mm, double b_mm);

struct Gradation {
  std::string name;
  std::vector<double> size_mm;          // strictly decreasing
  std::vector<double> percent_passing;  // cumulative % passing, non-increasing
};

// What is wrong with one sieve of a gradation: `index` is its position in the
// vectors given (so a caller can name the file line).
struct GradationProblem {
  std::size_t index;
  std::string message;
};
// Sizes positive and distinct, passing within 0-100 and not increasing as the sieve
// gets smaller (within `tolerance`, % passing), and not 0 % on every sieve (no
// material; the problem's index is then the largest sieve).
std::vector<GradationProblem> check_gradation(const std::vector<double>& size_mm,
                                              const std::vector<double>& percent_passing,
                                              double tolerance = 0.0);
// The problem with a gradation that passes 0 % on every sieve (nothing passes even the
// largest: a % retained column, or a blank record), or nullopt.
std::optional<std::string> nothing_passes(const std::vector<double>& percent_passing);
// Sorts by size (largest first) after check_gradation; throws InputError naming the
// gradation and the sieve.
Gradation make_gradation(std::string name, std::vector<double> size_mm, std::vector<double> percent_passing,
                         double tolerance = 0.0);

// % passing at any size: the listed value, log-linear interpolation between listed
// sieves, 100 above the largest sieve when it passes 100 % (or, when it does not,
// nothing); nothing below the smallest sieve.
std::optional<double> passing_at(const Gradation& g, double size_mm);

// Superpave (M 323 / R 35): nominal maximum aggregate size = one standard sieve
// larger than the first sieve to retain more than 10 % (cumulative); maximum size =
// one standard sieve larger than the NMAS. Sieves are steps of the Superpave series
// 63, 50, 37.5, 25, 19, 12.5, 9.5, 4.75, 2.36, ... mm. Throws InputError when no
// listed sieve retains more than 10 %.
double nominal_maximum_size(const Gradation& g);
double maximum_size(const Gradation& g);
// Next larger size in the Superpave series (e.g. 9.5 -> 12.5).
double next_larger_sieve(double size_mm);
// Bailey method nominal maximum particle size: one standard sieve larger than the
// first sieve to retain more than 15 % (Vavrik et al. 2002).
double nominal_maximum_particle_size(const Gradation& g);

// 0.45-power maximum density line: P = 100 (d / D)^0.45, D = maximum size (FHWA).
double max_density_passing(double size_mm, double maximum_size_mm);

struct ControlPoint {
  double size_mm;
  std::optional<double> min_pct, max_pct;
};
// AASHTO M 323 gradation control points for NMAS 37.5, 25, 19, 12.5, 9.5, 4.75 mm.
std::vector<ControlPoint> control_points(double nmas_mm);

struct ControlCheck {
  ControlPoint point;
  std::optional<double> passing;   // nothing when the sieve is not in the gradation
  bool pass = false;
};
// % passing is compared with the limits after rounding to 0.1 % (reporting precision).
std::vector<ControlCheck> check_control_points(const Gradation& g, double nmas_mm);
bool all_pass(const std::vector<ControlCheck>& checks);
// The verdict over the listed sieves: false when one fails, nothing (undetermined) when
// none fails but a control sieve is not in the gradation, true when every one passes.
std::optional<bool> control_points_pass(const std::vector<ControlCheck>& checks);

// Bailey method: half sieve HS = 0.5 NMPS, primary control sieve PCS = 0.22 NMPS,
// secondary SCS = 0.22 PCS, tertiary TCS = 0.22 SCS, each the closest standard
// sieve; CA = (P_HS - P_PCS) / (100 - P_HS), FAc = P_SCS / P_PCS, FAf = P_TCS / P_SCS.
struct Bailey {
  double nmps_mm = 0, half_sieve_mm = 0, pcs_mm = 0, scs_mm = 0, tcs_mm = 0;
  double ca_ratio = 0, fac_ratio = 0, faf_ratio = 0;
};
// `nmps_mm` overrides the gradation's own NMPS. Either must pass check_bailey_nmps.
Bailey bailey_ratios(const Gradation& g, std::optional<double> nmps_mm = {});
// NMPS sizes the Bailey control sieves cover on the 50-0.075 mm series.
inline constexpr double bailey_nmps_min_mm = 4.75, bailey_nmps_max_mm = 100.0;
// InputError unless 4.75 mm <= nmps_mm <= 100 mm (finite, positive).
void check_bailey_nmps(double nmps_mm);
// The standard sieve closest (in mm) to a computed control-sieve size.
double closest_standard_sieve(double size_mm);

// Fineness modulus (ASTM C125): sum of cumulative % retained on 75, 37.5, 19, 9.5,
// 4.75, 2.36, 1.18, 0.6, 0.3 and 0.15 mm, divided by 100. Sieves above the largest
// listed count as 0 % retained when that sieve passes 100 %.
double fineness_modulus(const Gradation& g);

// Surface area, m^2/kg of aggregate, by the Hveem factors of MS-2 (ft^2/lb: 2 for the
// total, 2 on 4.75 mm, 4 on 2.36, 8 on 1.18, 14 on 0.6, 30 on 0.3, 60 on 0.15 and
// 160 on 0.075 mm, times % passing / 100; 1 ft^2/lb = 0.204816 m^2/kg).
double surface_area(const Gradation& g);
// Average film thickness, micrometres: T = 1000 (Pbe / Gb) / (SA Ps), the effective
// binder volume (L per 100 kg of mix) spread over the aggregate surface (m^2).
double film_thickness_um(double pbe_pct, double gb, double surface_area_m2_per_kg, double ps_pct);

// Combined gradation of a blend: sum p_i P_i / sum p_i on the sieves every stockpile
// lists (at most 100). Proportions are % and must be >= 0 and sum to 100 (within 0.05).
Gradation combine(const std::vector<Gradation>& stockpiles, const std::vector<double>& proportions_pct,
                  std::string name = "blend");

// ---- summary ---------------------------------------------------------------------------
// Everything `mixtool gradation` reports for a gradation, in one call.
struct SummaryOptions {
  std::optional<double> nmas_mm;  // NMAS for the control points (default: each gradation's own)
  std::optional<double> nmps_mm;  // NMPS for the Bailey control sieves (default: each gradation's own)
  // Film thickness (with pbe_pct and gb): Ps = 100 - pb_pct, or 100 - pbe_pct without pb_pct.
  std::optional<double> pbe_pct, pb_pct, gb;
};

// A property that cannot be computed for this gradation (no sieve retains 10 %, a
// sieve missing for the fineness modulus, ...) is empty, with a note saying why:
// "NAME: WHAT not computed: WHY".
struct Summary {
  Gradation gradation;
  std::optional<double> nmas_mm, maximum_size_mm, nmps_mm;
  double control_nmas_mm = 0.0;  // the NMAS the control points were judged at; 0: none
  std::vector<ControlCheck> control;
  std::optional<Bailey> bailey;
  std::optional<double> fineness_modulus, surface_area_m2_per_kg, film_thickness_um;
  std::vector<std::string> notes;
};

// Checks the options (InputError naming the SummaryOptions field: an NMAS without
// control points, an NMPS outside check_bailey_nmps, pbe_pct without gb), then
// summarises each gradation.
std::vector<Summary> summarize(const std::vector<Gradation>& gradations, const SummaryOptions& options);

}  // namespace mix::gradation
