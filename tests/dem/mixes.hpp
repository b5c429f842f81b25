// Mixes the DEM tests share.
#pragma once

#include "mix/dem/gyratory.hpp"

namespace mix::dem::testing {

inline MixDesign indiana_n50() { return calibration_mix(); }  // Table 5.3 gradation, Table 4.1 Cat 3 N50

}  // namespace mix::dem::testing
