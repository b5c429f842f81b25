#pragma once
// Packing density of a graded granular material: de Larrard's compressible packing model
// (CPM; F. de Larrard, Concrete Mixture Proportioning, E & FN Spon 1999, Section 1.2).
// Each size class i (diameter d_i, volume fraction y_i of the solids, residual packing
// β_i of the class alone) gives a virtual packing γ_i when it is the dominant class,
// through the loosening effect of the finer classes and the wall effect of the coarser
// ones; the virtual packing is γ = min γ_i, and the actual packing φ of a protocol with
// compaction index K solves K = Σ (y_i/β_i) / (1/φ − 1/γ_i).
#include <cstddef>
#include <vector>

#include "mix/gradation.hpp"

namespace mix::packing {

// de Larrard's compaction indices (1999, Section 1.2) of the packing protocols.
inline constexpr double kCompactionIndexPouring = 4.1;
inline constexpr double kCompactionIndexRodding = 4.5;
inline constexpr double kCompactionIndexVibration = 4.75;
inline constexpr double kCompactionIndexVibrationCompression = 9.0;  // vibration + 10 kPa

struct SizeClass {
  double size_mm = 0;            // the class's characteristic diameter, > 0
  double volume_fraction = 0;    // y_i ≥ 0; the fractions are normalised to sum 1
  double residual_packing = 0;   // β_i in (0, 1): the class packed alone, virtually
};

struct PackingResult {
  double virtual_packing = 0;        // γ = min over the classes present of γ_i
  double packing = 0;                // φ at the compaction index (< γ)
  std::size_t dominant_class = 0;    // index (into the classes given) of the class with γ_i = γ
  std::vector<double> class_virtual_packing;  // γ_i per class given (0 for absent classes)
};

// Throws InputError naming the class and field (`classes[2].size_mm -1: ...`) when a
// size is not positive, a fraction negative, β outside (0, 1), no fraction positive, or
// the compaction index is not positive and finite.
PackingResult compressible_packing(const std::vector<SizeClass>& classes, double compaction_index);

// The size classes of a gradation's material passing the sieve `top_mm` (which must be
// one of its sieves or above them): one class between each pair of consecutive sieves
// at and below it, of size √(d_upper d_lower), and the pan (passing the smallest sieve)
// as one class of size `pan_size_ratio` × the smallest sieve; every class with residual
// packing β. Fractions are of the material passing top_mm. Empty when nothing passes.
std::vector<SizeClass> classes_passing(const gradation::Gradation& g, double top_mm, double residual_packing,
                                       double pan_size_ratio);

}  // namespace mix::packing
