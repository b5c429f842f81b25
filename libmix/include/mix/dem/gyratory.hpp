#pragma once
// Gyratory compaction of a candidate gradation (Section 4.6, AASHTO T 312): coarse
// aggregate generated loose, settled by gravity into the mould with the FAM coating
// gaps, then compacted by a bottom plate servo-controlled to 600 kPa while the mould
// axis, tilted 1.25°, precesses at 30 rpm. %Gmm(N) = 100 φ_vf with φ_vf of Eq 4.6.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mix/dem/types.hpp"
#include "mix/gradation.hpp"
#include "mix/packing.hpp"

namespace mix::dem {

struct MixDesign {
  // Sieve openings (mm) and cumulative % passing, any order (the DEM sorts and checks
  // them); the name is not used.
  mix::gradation::Gradation gradation;
  double pb_pct = 0;   // binder content, % of total mix
  double gsb = 0;      // aggregate bulk specific gravity
  double gb = 0;       // binder specific gravity
  double gmm = 0;      // maximum specific gravity
  double coarse_cut_mm = 2.36;  // explicit particles are those retained on this sieve
};

// Volumes per 100 g of mix (cm³): coarse aggregate V_ca = Ps·(1 − P_cut)/Gsb, voidless
// mix 100/Gmm, FAM V_FAM = 100/Gmm − V_ca (fines + binder, absorption included through Gmm).
// The fines (aggregate passing the cut sieve) V_fines = Ps·P_cut/Gsb, so that
// V_FAM − V_fines is the effective (unabsorbed) binder.
// The CPM settings of MixVolumes::fines_packing (one source for the library and docs).
inline constexpr double kFinesCompactionIndex = packing::kCompactionIndexVibrationCompression;
inline constexpr double kFinesResidualPacking = 0.60;   // β of a crushed sand size class
inline constexpr double kFinesPanSizeRatio = 0.4;       // the pan's class size / smallest sieve
struct MixVolumes {
  double coarse_fraction_of_aggregate = 0;  // retained on the cut sieve
  double v_ca = 0, v_fam = 0, v_binder = 0;
  double v_fines = 0;
  double phi_vol = 0;  // V_ca / V_FAM (Eq 4.5)
  double fines_fraction_of_fam = 0;  // V_fines / V_FAM: the solid fraction of the voidless FAM
  // The fines' packing density by de Larrard's CPM (mix/packing.hpp) at the compaction
  // index of vibration + compression (K = 9), one class per sieve interval below the cut
  // sieve (β = 0.60, the pan at 0.4 × the smallest sieve); 0 when the gradation has no
  // sieve at the cut or nothing passes it.
  double fines_packing = 0;
};
MixVolumes mix_volumes(const MixDesign& mix);  // throws InputError on impossible inputs

// The mix the defaults (fam_scale, material.friction, kCalibrationMouldDmax) were
// calibrated on: Indiana Cat 3 N50, the Table 5.3 gradation
// (datasets/indiana_sp5_mix_design.csv) with the Table 4.1 volumetrics (Gb 1.03, which
// Table 5.11 gives for Rep. SP5 only).
MixDesign calibration_mix();

// The gradation's maximum aggregate size d_max (mm): Superpave's maximum size (M 323, one
// sieve larger than the NMAS; mix::gradation::maximum_size), or the largest particle the
// DEM generates when that is smaller (a single-sized material such as the report's
// Chapter 3 spheres, d_max = 2.4 mm; the top of the largest size class: the smallest
// sieve passing 100 %, or 1.5 × the largest sieve). A few oversize particles above it do
// not change it. Mould sizes in multiples of it are those of the chamber study (Fig 3.4).
double maximum_size_mm(const MixDesign& mix);

// Mould-size extrapolation (report Fig 3.4; README): a wall layer of fixed thickness makes
// φ(D) = φ∞ − c/D, so the same seed's specimens in two or more small moulds are fitted per
// gyration by least squares in 1/D and evaluated at the target D. The moulds are given
// either as particle counts or as diameters in multiples of d_max (not both).
struct MouldExtrapolation {
  std::vector<std::size_t> particles;  // mould sizes as particle counts; empty = one mould, no extrapolation
  std::vector<double> diameters_dmax;  // or mould diameters / d_max (each ≥ 2; see GyratorySettings::mould_diameter_dmax)
  double target_diameter_mm = 150;
  std::size_t mould_count() const { return particles.empty() ? diameters_dmax.size() : particles.size(); }
};

// A specimen at the end of a gyration (ParaView snapshots). SI units; per-sphere arrays.
struct GyrationSnapshot {
  int specimen = 1;                 // 1-based, in simulate_replicates' order (each mould of an extrapolation is one)
  int gyration = 0;
  double percent_gmm = 0, height_mm = 0, plate_pressure_kPa = 0;  // plate pressure: mean over the gyration
  double time_s = 0;                // simulated time since the start of compaction
  // mould: cylinder of radius about the line through pivot along axis, plates at z_bottom, z_top
  double mould_radius_m = 0, z_bottom_m = 0, z_top_m = 0;
  std::array<double, 3> axis{0, 0, 1}, pivot{0, 0, 0};
  std::vector<std::array<double, 3>> position;  // sphere centres (m)
  std::vector<double> radius;                   // m
  std::vector<std::size_t> particle;            // stable particle (body) id
  std::vector<std::array<double, 3>> velocity;  // of the sphere's body centre (m/s)
  std::vector<std::size_t> contacts;            // particle–particle contacts of the sphere's body
  std::vector<double> fam_gap_m;                // smallest FAM gap of the body to another (m; < 0 overlap; inf none)
};

// Checks that stop a run whose curve cannot be trusted (NumericalError, exit code 3),
// issue 22; tested at the end of every gyration.
struct RunChecks {
  double pressure_tolerance = 0.10;     // |mean plate pressure of a gyration − target| / target
  double max_inertial_number = 0.05;    // I of Eq 3.7 at the gyratory shear rate: quasi-static flow
  double max_mean_overlap = 0.015;      // mean δ/d of the particle contacts over the compaction
  double max_overlap = 0.08;            // largest δ/d
  double max_percent_gmm = 100;         // denser than voidless mix is not physical
  // FAM solves that end at the iteration limit (or break down): more than this fraction
  // of the steps flags the run (GyratoryResult::fam_solver_flagged), it does not stop it
  double max_solver_limit_fraction = 0.01;
};

// The mould the defaults (fam_scale, material.friction) were calibrated in, in d_max.
inline constexpr double kCalibrationMouldDmax = 2.79;

// The largest accepted GyratorySettings::dt_fraction, and the default, per non-contact law.
// Under the FAM law the implicit drag overdamps the contacts: 0.6 t_R is stable and within
// 0.03 %Gmm of 0.15 t_R (composites, spheres, E/1–E/100, 200 to 16 000 particles). Without
// it (newtonian, none) the contacts are undamped but for their restitution, and specimens
// diverge at 0.6 t_R: they keep 0.3 (docs/dem/validation.md, Time step).
inline constexpr double kMaxDtFractionFam = 0.6;
inline constexpr double kMaxDtFractionOther = 0.3;

// The first iterate of each step's FAM conjugate-gradient solve. previous: the last step's
// solution. extrapolated: its linear extrapolation from the last two steps, 2 u(n−1) −
// u(n−2), which starts nearer on a smooth trajectory — at the 0.6 t_R step the iterations
// per step fall from 1.6 to 1.0 in the 2.79 d_max mould, and from 2.1 to 1.0 at 100 mm
// (docs/dem/validation.md, Time step and Performance). Both converge to the same tolerance;
// under the FAM law the curves then differ by less than 0.04 %Gmm. automatic (the
// default): extrapolated under the FAM law, previous under newtonian and none, whose
// sphere trials of Section 3.2 move by up to 0.4 %Gmm with the start (their trajectories
// are that sensitive to the solve's tolerance), so they keep the start they were set up with.
enum class FamWarmStart { automatic, previous, extrapolated };
// GyratorySettings::fines_packing_ratio for which Indiana Cat 3 N50 (calibration_mix())
// keeps the φ* = V_fines/V_FAM = 0.747314 of its calibration: 0.747314 over its fines'
// CPM packing (MixVolumes::fines_packing, 0.724694): the fines jam 3 % above their packing
// at K = 9, the FAM under the gyratory being compacted harder than vibration under 10 kPa.
inline constexpr double kFinesPackingRatioCat3 = 1.031214;

// The gyration of fam_bingham_number's reference shear rate γ̇₀ (AASHTO T 312's speed and
// the report's angle).
inline constexpr double kBinghamTiltDeg = 1.25, kBinghamRpm = 30;

struct GyratorySettings {
  int gyrations = 50;
  // The mould, the first of these that is set: diameter_mm (> 0), particles (> 0), else
  // mould_diameter_dmax. The default is the calibration's mould: 2.79 d_max, the one 300
  // particles of Cat 3 N50 make (D = 34.9 mm, d_max 12.5 mm), so that every mix is
  // predicted in the mould the calibration absorbed its mould effect in, relative to its
  // own maximum size (docs/dem/validation.md, Mould size in d_max).
  std::size_t particles = 0;      // coarse particles (the diameter follows); at least 20
  double diameter_mm = 0;         // mould diameter, mm (the particle count follows)
  // Mould diameter as a multiple of the gradation's maximum size (maximum_size_mm), the
  // unit of the report's chamber study (converged from 7.07 d_max, Fig 3.4): D = this ×
  // d_max, the particle count from D, the gradation and the fill height (height_ratio).
  // At least 2, at most the 400 000 particles (about 2 GB) the engine holds.
  double mould_diameter_dmax = kCalibrationMouldDmax;
  Shape shape = Shape::composite;
  double shape_ratio = 0.5;       // R2/R1, S = 0.117 (Eq 4.1)
  double viscosity_cP = 250;      // binder at compaction temperature (Section 4.6.1)
  LubricationModel lubrication = LubricationModel::fam;
  double fam_scale = 1.2e6;       // calibration multiplier on the FAM stresses (Cat 3 N50 at E/5, see README)
  // β of the FAM air dilation x_air = β V_air/V_FAM (volume conservation: the air voids
  // are in the FAM, which jams as they close); 0 = the report's flow-only dilation.
  double air_dilation = 1.0;
  // φ*, the solid fraction at which the fines of the FAM jam (Eq 3.12's φc for the FAM
  // as a suspension of fines in binder): x_air = β [φ* (V_FAM + V_air)/V_fines − 1]₊, so
  // the binder and fines contents set how far the FAM is from jamming. 0 = x_air = β
  // V_air/V_FAM (the same law with φ* equal to each mix's own V_fines/V_FAM).
  double fines_jamming_fraction = 0;
  // φ* from the fines' own packing: φ* = this × MixVolumes::fines_packing (de Larrard's
  // CPM), so that a FAM whose fines pack looser jams at a lower solid fraction (nearer jamming at the same voids). 0 = off;
  // exclusive with fines_jamming_fraction. kFinesPackingRatioCat3 gives the Cat 3 N50
  // calibration its φ* = 0.747314 (docs/dem/model.md, FAM composition).
  double fines_packing_ratio = 0;
  // Bingham number B = σ_y/(η_f γ̇₀) of the FAM, γ̇₀ the shear rate of a 1.25° gyration at
  // 30 rpm: the FAM's viscosity becomes η_f (1 + B γ̇₀/γ̇) at the specimen's current
  // deformation rate γ̇ (the gyration's shear rate, or the ram's axial compression rate
  // where that is larger, as before the tilt; at least 0.1 % of γ̇₀), so that a FAM with
  // a yield stress flows as far per gyration whatever its duration and flows further at a
  // larger angle. 0 = off (a Newtonian FAM, whose specimen creeps with time under the ram;
  // docs/dem/model.md, FAM yield stress).
  double fam_bingham_number = 0;  // γ̇₀ at kBinghamTiltDeg and kBinghamRpm
  double roughness_fraction = 0.05;  // roughness t as a fraction of the coating thickness
  double time_compression = 400;  // k: a 2 s gyration lasts 2/k s; η_f ÷ k keeps Iv
  double stiffness_reduction = 5;    // E ÷ this (E/5: within ~0.3 %Gmm of the full modulus; README)
  // dt = fraction × Rayleigh time of the smallest particle; 0 = the law's largest stable
  // step (max_dt_fraction: 0.6 under the FAM law, 0.3 under newtonian and none)
  double dt_fraction = 0;
  double pressure_kPa = 600;
  double tilt_deg = 1.25;
  double rpm = 30;
  double height_ratio = 0.71;     // voidless specimen height / diameter (4.7 kg in 150 mm)
  // full-scale properties (E is divided above); μ = 0.1266 is the Cat 3 N50 calibration at
  // E/5 (README), against the report's 0.1 of Section 4.6.2
  Material material{2650.0, 29e9, 0.20, 0.2, 0.1266, 0.1};
  std::uint64_t seed = 1;
  // Threads: simulate_gyratory uses them within the specimen; simulate_replicates runs
  // its specimens in parallel, one thread each (at most one worker per specimen), and
  // gives spare threads to the specimens only from 4000 particles on (below that a
  // second thread inside a specimen was measured slower). Results are bitwise the same
  // for every thread count (fixed-order sums).
  int threads = 1;
  RunChecks checks;
  int fam_max_iterations = 40;    // conjugate-gradient iterations per FAM solve (1..1000)
  FamWarmStart fam_warm_start = FamWarmStart::automatic;  // the first iterate of each step's FAM solve
  MouldExtrapolation extrapolation;  // used by simulate_replicates (and so by calibrate)
  // Progress (fraction 0..1 of the run, phase name) and per-gyration snapshots.
  std::function<void(double, const std::string&)> progress;
  std::function<void(const GyrationSnapshot&)> snapshot;
};

// Whether the one mould of `s` is sized in d_max (mould_diameter_dmax): neither diameter_mm
// nor particles is set. (An extrapolation's moulds are its own, MouldExtrapolation.)
inline bool uses_mould_dmax(const GyratorySettings& s) { return s.diameter_mm == 0 && s.particles == 0; }

// The full-size (150 mm) route: the 1/D extrapolation from 300- and 2000-particle moulds
// with its own Cat 3 N50 calibration (FAM scale 3.422e6, μ = 0.4569, made at E/100), since
// a calibration holds only for the mould it was made in; the mean-overlap limit is raised to
// the 2.5 % of d that E/100 needs (RunChecks). Other settings as `base`.
GyratorySettings full_size_settings(GyratorySettings base = {});

// The names of the particle shapes and non-contact laws ("sphere", "composite"; "fam",
// "newtonian", "none"), and their inverses. A parse error is an InputError that calls the
// value `what` ("shape", or a caller's own name for it, such as a command-line option).
const char* shape_name(Shape shape);
Shape parse_shape(const std::string& name, const std::string& what = "shape");
const char* lubrication_name(LubricationModel law);
LubricationModel parse_lubrication(const std::string& name, const std::string& what = "lubrication");

// The largest stable dt_fraction of a non-contact law (kMaxDtFractionFam or kMaxDtFractionOther).
double max_dt_fraction(LubricationModel law);
// The step a run of `settings` takes, as a fraction of the Rayleigh time: dt_fraction, or
// max_dt_fraction(lubrication) when it is 0.
double effective_dt_fraction(const GyratorySettings& settings);
// The warm start a run of `settings` uses: fam_warm_start, or for automatic, extrapolated
// under the FAM law and previous under the others.
FamWarmStart effective_fam_warm_start(const GyratorySettings& settings);

// The mould `settings` asks for (mould_diameter_dmax, diameter_mm or particles) and the
// particle count it holds, as simulate_gyratory sizes it: the voidless specimen π/4
// height_ratio D³ holds the coarse aggregate φ_vol/(1 + φ_vol) of it; a given diameter
// is kept and the count rounded, a given count sets the diameter. Throws InputError.
struct MouldSize {
  double diameter_mm = 0;
  std::size_t particles = 0;
  double d_max_mm = 0;  // maximum_size_mm(mix)
};
MouldSize mould_size(const MixDesign& mix, const GyratorySettings& settings);

struct GyratoryResult {
  std::vector<int> gyration;            // 1..N
  std::vector<double> percent_gmm;      // at the end of each gyration
  std::vector<double> height_mm;        // plate distance
  std::vector<double> pressure_kPa;     // mean bottom-plate pressure over the gyration
  std::vector<double> pressure_rms_kPa; // RMS deviation from the target over the gyration
  double loose_percent_gmm = 0;         // after settling (coated particles), before load
  double initial_percent_gmm = 0;       // under 600 kPa, before the first gyration (N = 0)
  // diagnostics
  std::size_t particles = 0, spheres = 0;
  double diameter_mm = 0, d_max_mm = 0, d_mean_mm = 0, coating_mm = 0;
  double coarse_cut_mm = 0;             // explicit particles are those retained on this sieve
  double phi_vol = 0;
  double rayleigh_time_s = 0, dt_s = 0;
  double inertial_number = 0, viscous_number = 0, mean_overlap_ratio = 0, max_overlap_ratio = 0;
  double gyration_time_s = 0;           // simulated duration of one gyration
  std::size_t steps = 0, settle_steps = 0;
  double lubrication_iterations = 0;    // mean conjugate-gradient iterations per step
  double wall_seconds = 0;
  double settle_wall_seconds = 0;       // of which specimen preparation (generation + settling)
  std::size_t rebuilds = 0;             // neighbour-list builds
  double contacts_per_particle = 0;     // mean over the compaction (particle–particle sphere contacts × 2 / bodies)
  // FAM conjugate-gradient solves (one per compaction step with lubricated
  // pairs): how many ended at the iteration limit or broke down, and whether that
  // exceeded RunChecks::max_solver_limit_fraction
  std::size_t fam_solves = 0, fam_iteration_limit = 0, fam_breakdown = 0;
  bool fam_solver_flagged = false;
};

// Throws InputError naming the option when a setting is non-finite or out of its range
// (simulate_gyratory calls it; callers may check before starting long work).
void validate_settings(const MixDesign& mix, const GyratorySettings& settings);
// The φ* a run uses: fines_jamming_fraction when set, else fines_packing_ratio × the mix's
// fines packing; 0 when neither is set (x_air = β V_air/V_FAM).
double fines_jamming_in_use(const MixVolumes& volumes, const GyratorySettings& settings);
// The FAM's air dilation x_air (fines_jamming_fraction above) at air voids V_air = a V_FAM.
double fam_air_dilation(const MixVolumes& volumes, const GyratorySettings& settings, double air_per_fam);
GyratoryResult simulate_gyratory(const MixDesign& mix, const GyratorySettings& settings);

// The 1/D law fitted per gyration (and to the loose and N = 0 densities) across `runs`,
// specimens of one mix in different moulds, evaluated at target_diameter_mm. Heights are
// scaled from the largest mould (h ∝ D/φ), pressures averaged, run costs summed.
GyratoryResult extrapolate_in_diameter(const std::vector<GyratoryResult>& runs, double target_diameter_mm);

// A predicted and a measured curve at the gyrations present in both (N ≥ 1), in the
// measured curve's order.
struct CommonGyrations {
  std::vector<double> n, predicted, measured;
};
CommonGyrations common_gyrations(const std::vector<int>& n_pred, const std::vector<double>& pred,
                                 const std::vector<int>& n_meas, const std::vector<double>& meas);

// Root-mean-square difference over the gyrations present in both (N ≥ 1).
double curve_rmse(const std::vector<int>& n_pred, const std::vector<double>& pred,
                  const std::vector<int>& n_meas, const std::vector<double>& meas);

// Mean and spread over replicate specimens (seeds seed, seed+1, ...).
struct ReplicateSummary {
  std::vector<int> gyration;
  std::vector<double> mean, stdev, min, max;
  std::vector<GyratoryResult> runs;         // one per replicate (extrapolated when settings.extrapolation is set)
  std::vector<GyratoryResult> mould_runs;   // with extrapolation: replicate-major, one per mould size
};
// The replicate curves summarised; pure (no I/O), shared by predict and calibrate.
void summarise_replicates(ReplicateSummary& s);
ReplicateSummary simulate_replicates(const MixDesign& mix, const GyratorySettings& settings, int replicates);

// Calibration (Section 4.5/4.6): Nelder–Mead on up to three parameters against one
// measured curve, each evaluation the mean of `replicates` specimens.
struct CalibrationSettings {
  bool fit_fam_scale = true, fit_friction = true, fit_shape_ratio = false;
  int max_evaluations = 20;
  int replicates = 2;
  // Nelder–Mead starting simplex: step in log(fam_scale), log(μ), logit(R2/R1); 0.5 is a factor
  // 1.65 (a search from a guess), ~0.2 refines around a known point.
  double initial_step = 0.5;
  std::function<void(int, double, const std::vector<double>&)> on_evaluation;
  // How an evaluation's specimens are simulated, from its settings (seed = the first
  // replicate's); empty = simulate_replicates(mix, settings, replicates). dem/tasks.hpp
  // runs them as tasks.
  std::function<ReplicateSummary(const GyratorySettings&)> simulate;
};
struct CalibrationResult {
  double fam_scale = 1, friction = 0.1, shape_ratio = 0.5;
  double rmse = 0;
  int evaluations = 0;
  ReplicateSummary best;
  std::vector<std::vector<double>> history;  // per evaluation: params..., rmse
};
CalibrationResult calibrate(const MixDesign& mix, const GyratorySettings& start, const std::vector<int>& n_meas,
                            const std::vector<double>& meas_percent_gmm, const CalibrationSettings& cs);

}  // namespace mix::dem
