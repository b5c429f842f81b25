#pragma once
// Plain types of the DEM's public API (mix/dem/gyratory.hpp): the aggregate's material,
// the particle shape and the non-contact law (the gradation is mix::gradation's). The
// engine, the contact and FAM laws and the particle generator that use them are private
// (libmix/src/dem).

namespace mix::dem {

struct Material {
  double density = 2650.0;     // kg/m³ (Section 3.2)
  double youngs = 29e9;        // Pa
  double poisson = 0.20;
  double restitution = 0.2;    // coefficient of restitution, Section 3.2 "around 0.2"
  double friction = 0.1;       // particle–particle μ (Section 4.6.2, Foerster et al.)
  double wall_friction = 0.1;  // particle–wall μ
};

// Spheres, or the report's composite particle (Section 4.3.1): a main sphere R1 plus a
// peripheral sphere R2 centred on its surface, one rigid body.
enum class Shape { sphere, composite };

// Non-contact forces between coarse aggregates: none, the FAM law (Section 3.3, Eqs
// 3.7–3.18) or Newtonian lubrication (Eqs 3.3–3.4).
enum class LubricationModel { none, fam, newtonian };

}  // namespace mix::dem
