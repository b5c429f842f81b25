#pragma once
// Volumetric properties of compacted asphalt mixtures: the weight-volume relations
// of the Asphalt Institute MS-2 (7th ed., 2014, "Volumetric properties of compacted
// paving mixtures"), AASHTO R 35 / M 323 and the NCAT HMA handbook (Brown et al.
// 2009, the relations the report's Section 5.2 uses). Gravities are dimensionless
// (water = 1); every percentage is by mass of total mix unless the name says
// otherwise (Pba is by mass of aggregate).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mix::volumetrics {

// ---- The relations, one per function ------------------------------------------
// Ps = 100 - Pb (aggregate content, % of total mix).
double aggregate_content(double pb_pct);
// Gse = (100 - Pb) / (100/Gmm - Pb/Gb): effective specific gravity of the aggregate
// from the maximum specific gravity of the mixture (MS-2).
double effective_specific_gravity(double gmm, double pb_pct, double gb);
// Gmm = 100 / (Ps/Gse + Pb/Gb): maximum specific gravity at another binder content
// with the effective gravity held constant (MS-2).
double max_specific_gravity(double gse, double pb_pct, double gb);
// Pba = 100 Gb (Gse - Gsb) / (Gsb Gse): absorbed binder, % of aggregate mass (MS-2).
double absorbed_binder(double gse, double gsb, double gb);
// Pbe = Pb - Pba Ps / 100: effective binder, % of total mix (MS-2).
double effective_binder(double pb_pct, double pba_pct, double ps_pct);
// Va = 100 (Gmm - Gmb) / Gmm: air voids (VTM), % of total volume (AASHTO T 269).
double air_voids(double gmm, double gmb);
// VMA = 100 - Gmb Ps / Gsb: voids in mineral aggregate, % of bulk volume (MS-2).
double vma(double gmb, double gsb, double ps_pct);
// VFA = 100 (VMA - Va) / VMA: voids filled with asphalt, % of VMA (MS-2).
double vfa(double vma_pct, double va_pct);
// %Gmm = 100 Gmb / Gmm (report Section 5.2).
double percent_gmm(double gmb, double gmm);
// DP = P0.075 / Pbe: dust proportion (AASHTO M 323).
double dust_proportion(double p0075_pct, double pbe_pct);
// G = sum P_i / sum (P_i / G_i): combined bulk (Gsb) or apparent (Gsa) gravity of a
// blend of stockpiles from their gravities and proportions (MS-2, AASHTO R 35).
double combined_specific_gravity(const std::vector<double>& proportions_pct,
                                 const std::vector<double>& gravities);

// ---- One specimen: any sufficient subset of inputs ----------------------------
enum class Origin { missing, input, computed, given };
const char* origin_name(Origin o);

struct Quantity {
  double value = 0.0;
  Origin origin = Origin::missing;
  bool known() const { return origin != Origin::missing; }
};

struct SpecimenInput {
  std::string name;
  // Measured inputs.
  std::optional<double> gmm, gmb, gb, pb_pct, gsb, gse, p0075_pct;
  // Values stated by the laboratory (e.g. a printed table): used where the inputs do
  // not determine the quantity, and compared with the computed value where they do.
  std::optional<double> ps_pct, pba_pct, pbe_pct, va_pct, vma_pct, vfa_pct;
  // A given Gse is used as measured; with this set, Gse comes from Gmm, Pb and Gb
  // whenever they are known and the given value is only compared with it.
  bool gse_from_gmm_first = false;
};

// A stated value that disagrees with the value computed from the inputs.
struct Discrepancy {
  std::string field;     // e.g. "pbe_pct"
  double given = 0.0;
  double computed = 0.0;
  std::string basis;     // which inputs the computed value comes from
};

struct Volumetrics {
  std::string name;
  Quantity gmm, gmb, gb, pb_pct, ps_pct, gsb, gse, pba_pct, pbe_pct, va_pct, vma_pct,
      vfa_pct, percent_gmm, p0075_pct, dust_proportion;
  // Gse from Gmm, Pb and Gb when Gse itself was given (otherwise equal to gse).
  std::optional<double> gse_from_gmm;
  std::vector<Discrepancy> discrepancies;
};

struct Tolerances {
  double gravity = 0.0015;   // stated vs computed specific gravity
  double percent = 0.06;     // stated vs computed percentage
  double vfa = 0.5;          // VFA amplifies the rounding of VMA and Va (Table 4.1: up to 0.23)
  double gse_below_gsb = 0.005;  // how far Gse may fall below Gsb (negative absorption)
};

// One input that cannot be physical: the field (column name) and what is wrong.
struct InputProblem {
  std::string field;
  std::string message;
};
std::vector<InputProblem> check_inputs(const SpecimenInput& in, const Tolerances& tol = {});

// The range check_inputs allows for a specific gravity (water = 1): 1-4 for a mixture
// (Gmm, Gmb) or an aggregate (Gsb, Gse); 0.95-1.15 for a paving binder (1.00-1.05 with
// a margin). Shared with the other analyses that take gravities (compaction).
inline constexpr double gravity_min = 1.0, gravity_max = 4.0;
inline constexpr double binder_gravity_min = 0.95, binder_gravity_max = 1.15;
// "FIELD G is outside LO-HI; it cannot be a specific gravity of WHAT" when g is not a
// finite number in [lo, hi]; nullopt when it is.
std::optional<std::string> gravity_problem(double g, const std::string& field, const std::string& what,
                                           double lo = gravity_min, double hi = gravity_max);

// Computes everything the inputs determine (stated values fill the gaps). Throws
// InputError naming the specimen and field when check_inputs finds a problem.
Volumetrics analyse(const SpecimenInput& in, const Tolerances& tol = {});

// ---- The designer's inverse questions -------------------------------------------
// Estimated properties at a target air-void content from one trial blend at one
// binder content (MS-2 / Superpave SP-2 "estimated" relations, generalised from 4 %
// to any target):
//   Pb,est  = Pb,trial + 0.4 (Va,trial - Va,target)
//   VMA,est = VMA,trial + C (Va,target - Va,trial), C = 0.1 if Va,trial < Va,target else 0.2
//   VFA,est = 100 (VMA,est - Va,target) / VMA,est
//   Pbe,est = Pb,est - Ps,est Gb (Gse - Gsb) / (Gse Gsb)        (when gravities given)
//   %Gmm@Nini,est = %Gmm@Nini,trial - (Va,target - Va,trial)    (when given)
struct Trial {
  double pb_pct = 0.0, va_pct = 0.0, vma_pct = 0.0;
  std::optional<double> gb, gse, gsb, p0075_pct, percent_gmm_nini;
};
struct Estimate {
  double target_va_pct = 0.0;
  double pb_pct = 0.0, vma_pct = 0.0, vfa_pct = 0.0;
  std::optional<double> pbe_pct, dust_proportion, percent_gmm_nini;
};
Estimate estimate_at_air_voids(const Trial& trial, double target_va_pct);

// Regressed air voids (WisDOT; report Sections 2.5 and 5.2): a mix designed at one
// air-void content (4 %) gets the virgin binder that fills the voids down to the
// target (3.5 % or 3 %) at the same aggregate structure. The added binder volume
// equals the removed void volume, so per unit bulk volume Gmb rises by Gb dVa/100,
// VMA is unchanged and Gse (hence absorption) stays constant.
struct RegressedDesign {
  double pb_pct = 0.0;           // new binder content, % of mix
  double added_binder_pct = 0.0; // new minus original binder content
  double gmb = 0.0, gmm = 0.0, va_pct = 0.0, vma_pct = 0.0, vfa_pct = 0.0;
};
RegressedDesign regressed_air_voids(double pb_pct, double gmm, double gmb, double gb,
                                    double target_va_pct, std::optional<double> gsb = {});

// ---- Volumetric criteria (AASHTO M 323) -------------------------------------------
// Minimum VMA, % (M 323 Table 6): 37.5 mm 11, 25 mm 12, 19 mm 13, 12.5 mm 14,
// 9.5 mm 15, 4.75 mm 16. Throws InputError for another NMAS.
double vma_minimum(double nmas_mm);
// VFA range, % (M 323 Table 6) by design traffic in million ESALs: < 0.3: 70-80;
// 0.3 to < 3: 65-78; >= 3: 65-75; with the footnotes for 9.5 mm (>= 3 million: 73-76),
// 4.75 mm (75-78), 25 mm (< 0.3 million: lower limit 67) and 37.5 mm (lower 64).
std::pair<double, double> vfa_range(double traffic_million_esals, double nmas_mm);
// Dust proportion range: 0.6-1.2 (M 323), 0.9-2.0 for 4.75 mm mixtures.
std::pair<double, double> dust_proportion_range(double nmas_mm);

struct Criterion {
  std::string name;     // "vma_pct", "vfa_pct", "dust_proportion"
  double value = 0.0;
  std::optional<double> min, max;
  bool pass = false;
};
// The checks the known quantities allow (VMA needs the NMAS, VFA the traffic too).
std::vector<Criterion> check_criteria(const Volumetrics& v, std::optional<double> nmas_mm,
                                      std::optional<double> traffic_million_esals);

}  // namespace mix::volumetrics
