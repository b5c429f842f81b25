#pragma once
// Coarse-aggregate particles: sizes sampled from a gradation (sieve intervals, by mass)
// and shapes — spheres or the report's composite particle (Section 4.3.1): a main
// sphere R1 plus a peripheral sphere R2 centred on its surface, one rigid body.
#include <cstdint>
#include <random>
#include <vector>

#include "mix/dem/types.hpp"
#include "mix/gradation.hpp"

namespace mix::dem {


// Non-sphericity S = 1 - L/(2R) of a composite particle, Eq 4.1, with
// L = max(R1 + R2 + R1/√2, 2R1) and R = R1 + 0.5 R2; ratio = R2/R1.
double nonsphericity(double ratio);

// Mass properties of the union of the two spheres (per unit density), body frame with
// the axis through both centres as z and the origin at the centre of mass.
struct CompositeGeometry {
  double r1 = 0, r2 = 0;          // radii (m)
  double volume = 0;              // m³
  double z_main = 0, z_peri = 0;  // centre positions on the axis relative to the COM (m)
  double inertia_axial = 0;       // ∫ρ⊥² dV about the symmetry axis (m^5)
  double inertia_transverse = 0;  // about a transverse axis through the COM (m^5)
};
// Exact (polynomial Gauss–Legendre) integration over the axisymmetric union.
CompositeGeometry composite_geometry(double r1, double r2);
// Composite particle whose volume equals that of a sphere of diameter d (the size a
// sieve sees is taken as the volume-equivalent diameter).
CompositeGeometry composite_for_diameter(double diameter, double ratio);

// Monte Carlo estimate as in Section 4.3.1: random points in the enveloping box,
// fraction inside the union → volume, centroid and inertia. Used to verify the above.
struct MonteCarloMass {
  double volume = 0, centroid_z = 0, inertia_axial = 0, inertia_transverse = 0;
  double volume_std_error = 0;
};
MonteCarloMass monte_carlo_composite(double r1, double r2, std::size_t samples, std::uint64_t seed);


// Mass fractions of the coarse intervals [lower, upper) retained above `cut_mm`,
// from the gradation; the interval above the largest sieve with < 100 % passing is
// closed at 1.5 × that sieve (the next standard opening ratio). Throws InputError.
struct SizeClass {
  double lower_mm, upper_mm;
  double mass_fraction;  // of the coarse aggregate
};
std::vector<SizeClass> coarse_size_classes(const gradation::Gradation& g, double cut_mm);
// Mass percentage of aggregate passing `cut_mm` (interpolated in log size).
double percent_passing_at(const gradation::Gradation& g, double size_mm);

// Diameters (m) of `count` coarse particles: class counts so that the expected mass
// per class follows the gradation (mass uniform in size within a class, hence number
// density ∝ d⁻³), then sizes by inverse CDF within each class from stratified quantiles
// (one uniform draw in each of n equal quantile bins of an n-particle class); shuffled.
std::vector<double> sample_diameters(const std::vector<SizeClass>& classes, std::size_t count,
                                     std::mt19937_64& rng);
// Expected number of particles per unit coarse volume (1/m³), for choosing counts.
double particles_per_volume(const std::vector<SizeClass>& classes);

}  // namespace mix::dem
