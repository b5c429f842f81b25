"""mixtool.dem: the gyratory compaction curve of a gradation predicted by the DEM engine
(report Chapters 3-4). The run releases the GIL: other Python threads keep running."""
from __future__ import annotations

from . import _mixtool
from ._results import DemResult

__all__ = ["predict"]


def predict(gradation, pb_pct, gsb, gb, gmm, *, cut_mm=2.36, gyrations=None, particles=None, diameter_mm=None,
            extrapolate_from=None, full_size=False, shape="composite", shape_ratio=None, viscosity_cP=None,
            lubrication="fam", fam_scale=None, air_dilation=None, friction=None, wall_friction=None,
            restitution=None, time_compression=None, stiffness_reduction=None, dt_fraction=None, seed=1,
            replicates=3, threads=1, progress=None):
    """Predict %Gmm(N) of a mix: the mean, SD, min and max over `replicates` specimens
    (seeds seed, seed + 1, ...), with each run's curve and numerics.

    gradation: (sieve sizes mm, % passing), a mapping or a GradationResult; pb_pct,
    gsb, gb, gmm: the mix design. Settings left at None take the library's calibrated
    defaults (mix::dem::GyratorySettings): gyrations, particles (mould size),
    diameter_mm, shape ('composite' or 'sphere'), lubrication ('fam', 'newtonian',
    'none'), fam_scale, friction, ... extrapolate_from: particle counts of two or more
    small moulds for the 1/D extrapolation to diameter_mm (default 150); full_size:
    the 150 mm route with its own calibration. progress: called as progress(fraction,
    phase) from the simulating thread.
    """
    from . import _gradation_arrays  # the package's input conversion
    sizes, passing = _gradation_arrays(gradation, "gradation")
    return DemResult(_mixtool.dem.predict(
        sizes, passing, float(pb_pct), float(gsb), float(gb), float(gmm), float(cut_mm), gyrations, particles,
        diameter_mm, [] if extrapolate_from is None else [int(n) for n in extrapolate_from], bool(full_size), shape,
        shape_ratio, viscosity_cP, lubrication, fam_scale, air_dilation, friction, wall_friction, restitution,
        time_compression, stiffness_reduction, dt_fraction, int(seed), int(replicates), int(threads), progress))
