#pragma once
// Time–temperature superposition master curves.
//
// Dynamic modulus |E*|(T, f): all data of one mixture are shifted to the reduced
// frequency f_r = f * a_T (log10 a_T(Tref) = 0) and described by
//   sigmoid  (NCHRP 1-37A, AASHTO R 84):  log|E*| = delta + alpha / (1 + exp(beta + gamma log f_r))
//   richards (generalised sigmoid, Rowe et al. 2009):
//            log|E*| = delta + alpha / (1 + lambda exp(beta + gamma log f_r))^(1/lambda)
// Creep stiffness S(T, t): reduced time t_r = t / a_T and
//   power       log S = log S60 - m (log t_r - log 60)
//   polynomial  log S = a0 + a1 L + a2 L^2, L = log t_r - log 60   (AASHTO T 313 form)
//   cam         log S = log Sg - (w / v) log(1 + (t_r / tau)^v)     (CAM-type creep curve)
// Shift factors log10 a_T (T in °C, Tr = Tref):
//   free        one value per tested temperature other than Tref (Tref must be tested)
//   polynomial  a1 (T - Tr) + a2 (T - Tr)^2
//   wlf         -C1 (T - Tr) / (C2 + T - Tr)               (Williams, Landel, Ferry 1955)
//   arrhenius   Ea / (ln(10) R) (1/T_K - 1/Tr_K), Ea in kJ/mol
//   kaelble     -C1 (T - Tr) / (C2 + |T - Tr|)             (Kaelble 1985)
// All logarithms are base 10. Every parameter (curve and shift) is fitted at once on
// the log10 modulus with mix::fit::least_squares; residuals are in log10 units.
#include <Eigen/Dense>
#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mix::mastercurve {

inline constexpr double absolute_zero_C = -273.15;  // temperatures must be above it

enum class Model { sigmoid, richards, power, polynomial, cam };
enum class Shift { free, polynomial, wlf, arrhenius, kaelble };

Model parse_model(std::string_view name);   // InputError listing the choices
Shift parse_shift(std::string_view name);
std::string_view model_name(Model m);
std::string_view shift_name(Shift s);
// True for the creep-stiffness models (power, polynomial, cam).
bool is_creep(Model m);

// One measurement. For |E*| `x` is the loading frequency in Hz, for creep the loading
// time in s; `modulus` is |E*| or S(t) in the caller's unit (> 0).
struct Point {
  double temperature_C = 0.0;
  double x = 0.0;
  double modulus = 0.0;
};

struct Options {
  Model model = Model::sigmoid;
  Shift shift = Shift::polynomial;
  double tref_C = 0.0;
  double creep_time_s = 60.0;   // time of the reported S and m-value (BBR: 60 s)
  std::string unit = "GPa";     // unit of Point::modulus (named in parameter units)
};

// What a prediction needs: enough to save a fit and evaluate it later.
struct Curve {
  Model model = Model::sigmoid;
  Shift shift = Shift::polynomial;
  double tref_C = 0.0;
  std::string unit = "GPa";            // unit of the modulus
  std::vector<std::string> names;      // parameter names, curve parameters first
  Eigen::VectorXd p;                   // estimates
  Eigen::MatrixXd covariance;          // of p
  std::size_t dof = 0;                 // residual degrees of freedom
  // Free shift factors: the temperature belonging to each shift parameter.
  std::vector<double> shift_temperatures_C;
  std::size_t n_curve_parameters() const;
};

struct Parameter {
  std::string name;
  std::string unit;                    // e.g. "log10 GPa", "1/°C", "kJ/mol"
  double value = 0.0, std_error = 0.0;
  bool at_bound = false;
  bool fixed = false;                  // held at a limit the data could not resolve (see Fit::notes)
};

struct ShiftFactor {
  double temperature_C = 0.0;
  double log10_aT = 0.0, std_error = 0.0;  // std_error = 0 at Tref
  std::size_t points = 0;
  // Creep only: S and m-value at Options::creep_time_s from the master curve.
  double stiffness = 0.0, stiffness_se_log10 = 0.0;
  double m_value = 0.0, m_value_se = 0.0;
};

struct PointFit {
  double temperature_C = 0.0, x = 0.0;
  double log10_aT = 0.0;
  double reduced_x = 0.0;              // f * a_T (Hz) or t / a_T (s)
  double measured = 0.0, fitted = 0.0; // modulus, caller's unit
  double residual_log10 = 0.0;         // log10 measured - log10 fitted
};

struct Fit {
  Curve curve;
  std::vector<Parameter> parameters;
  std::vector<ShiftFactor> shift_factors;  // tested temperatures, ascending
  std::vector<PointFit> points;            // input order
  std::size_t n = 0, k = 0;                // points; estimated parameters (held ones excluded)
  double ssr = 0.0;                        // sum of squared log10 residuals
  double se = 0.0;                         // sqrt(ssr / (n - k))
  double sy = 0.0;                         // sample SD of log10 modulus
  double se_sy = 0.0, r_squared = 0.0;     // in log10 space (Pellinen & Witczak 2002)
  int iterations = 0;
  std::vector<double> start_ssr;           // final S from each automatic start
  std::vector<std::string> notes;          // parameters held fixed and why
};

// Fits one curve. `label` (e.g. the mixture) is used in error messages. Throws
// InputError for unusable data (non-positive values, fewer points than parameters,
// too few temperatures for the shift model) and NumericalError when no start converges.
Fit fit_master_curve(const std::vector<Point>& points, const Options& options,
                     const std::string& label = "data");

// Sum of squared log10 residuals of `p` for these points (for checking the optimum).
double sum_of_squares(const Curve& curve, const std::vector<Point>& points, const Eigen::VectorXd& p);

// log10 measured - log10 model for every point (the fit's residual vector).
std::vector<double> residuals_log10(const Curve& curve, const std::vector<Point>& points, const Eigen::VectorXd& p);

// log10 a_T at a temperature; InputError for a free-shift curve at an untested temperature.
double log10_shift(const Curve& curve, double temperature_C);
// log10 modulus of the master curve at a reduced frequency/time (log10 of it).
double log10_master(const Curve& curve, double log10_reduced_x);

struct Prediction {
  double temperature_C = 0.0, x = 0.0;
  double log10_aT = 0.0, reduced_x = 0.0;
  double modulus = 0.0;                 // caller's unit
  double se_log10 = 0.0;                // standard error of log10 modulus (delta method)
  double lower = 0.0, upper = 0.0;      // 95 % confidence interval of the mean curve
  double m_value = 0.0, m_value_se = 0.0;  // creep models only
};

// Number of parameters (curve, then shift) of a model; `free_temperatures` counts the
// free shift factors (tested temperatures other than Tref).
std::size_t parameter_count(Model model, Shift shift, std::size_t free_temperatures);

// |E*| at (T, f) or S at (T, t), with its uncertainty from the parameter covariance.
// InputError for a non-finite T or one at or below -273.15 °C, a non-positive x, or a
// curve whose parameter count does not match its model; NumericalError when a_T, the
// reduced frequency/time, the modulus or its interval fall outside double range.
Prediction predict(const Curve& curve, double temperature_C, double x);

// ---- saved fits ----------------------------------------------------------------------
// The file `mixtool mastercurve --save` writes and `--predict` reads (docs/json/README.md:
// format "mixtool-mastercurve-fit", version 1): the curves of one fit, one per mix,
// sharing the model, shift model, Tref and unit. Text in, text out (no file I/O).
struct NamedCurve {
  std::string mix;
  Curve curve;
};

// The JSON text (2-space indented, newline-terminated) of `curves`, which must not be
// empty; the model, shift, Tref and unit are those of the first curve. Non-finite
// numbers are written as null (and refused by load).
std::string save(const std::vector<NamedCurve>& curves);

// A matrix (a Curve's covariance) as save writes it and `mixtool mastercurve --format
// json` prints it: an array of rows, non-finite entries as null.
nlohmann::json matrix_json(const Eigen::MatrixXd& m);

// Parses a saved fit. `source` names it in errors (a path, "-"). Every field is checked
// where it is read: InputError naming the JSON path (e.g. "curves[1].covariance[0][2]")
// for a value that is not a finite number, a temperature at or below -273.15 °C, a
// negative variance, a dof that is not a whole number >= 1, parameter names that do
// not match the model, and for a file with no curves.
std::vector<NamedCurve> load(std::string_view text, const std::string& source);

}  // namespace mix::mastercurve
