// Mixes the DEM tests share.
#pragma once

#include "mix/dem/gyratory.hpp"

namespace mix::dem::testing {

inline MixDesign indiana_n50() {  // Table 5.3 gradation, Table 4.1 Cat 3 N50 volumetrics
  MixDesign mix;
  mix.gradation.size_mm = {12.5, 9.5, 6.3, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  mix.gradation.percent_passing = {100.0, 95.6, 71.7, 60.1, 38.1, 24.6, 16.1, 9.5, 5.3, 4.0};
  mix.pb_pct = 6.0;
  mix.gsb = 2.692;
  mix.gb = 1.03;
  mix.gmm = 2.537;
  return mix;
}

}  // namespace mix::dem::testing
