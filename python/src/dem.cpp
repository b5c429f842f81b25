// mix::dem: the gyratory compaction curve of a gradation predicted by the DEM engine
// (replicate specimens, optionally the 1/D mould-size extrapolation). The GIL is
// released for the whole run; a progress callback takes it back only to report.
#include <algorithm>
#include <exception>
#include <fmt/format.h>

#include <string>

#include "bind.hpp"
#include "mix/dem/gyratory.hpp"
#include "mix/error.hpp"

namespace mixpy {
namespace {

namespace dem = mix::dem;
using Opt = std::optional<double>;

py::dict run_dict(const dem::GyratoryResult& r) {
  py::dict d;
  d["gyration"] = r.gyration;
  d["percent_gmm"] = nums(r.percent_gmm);
  d["height_mm"] = nums(r.height_mm);
  d["pressure_kPa"] = nums(r.pressure_kPa);
  d["pressure_rms_kPa"] = nums(r.pressure_rms_kPa);
  d["loose_percent_gmm"] = num(r.loose_percent_gmm);
  d["initial_percent_gmm"] = num(r.initial_percent_gmm);
  d["particles"] = r.particles, d["spheres"] = r.spheres;
  d["diameter_mm"] = num(r.diameter_mm), d["d_max_mm"] = num(r.d_max_mm), d["d_mean_mm"] = num(r.d_mean_mm);
  d["coating_mm"] = num(r.coating_mm), d["coarse_cut_mm"] = num(r.coarse_cut_mm), d["phi_vol"] = num(r.phi_vol);
  d["rayleigh_time_s"] = num(r.rayleigh_time_s), d["dt_s"] = num(r.dt_s);
  d["inertial_number"] = num(r.inertial_number), d["viscous_number"] = num(r.viscous_number);
  d["mean_overlap_ratio"] = num(r.mean_overlap_ratio), d["max_overlap_ratio"] = num(r.max_overlap_ratio);
  d["gyration_time_s"] = num(r.gyration_time_s);
  d["steps"] = r.steps, d["settle_steps"] = r.settle_steps;
  d["lubrication_iterations"] = num(r.lubrication_iterations);
  d["wall_seconds"] = num(r.wall_seconds), d["settle_wall_seconds"] = num(r.settle_wall_seconds);
  d["rebuilds"] = r.rebuilds;
  d["contacts_per_particle"] = num(r.contacts_per_particle);
  return d;
}

}  // namespace

void bind_dem(py::module_& m) {
  auto sub = m.def_submodule("dem", "DEM gyratory compaction");
  sub.def(
      "predict",
      [](const std::vector<double>& sieve_mm, const std::vector<double>& percent_passing, double pb_pct, double gsb,
         double gb, double gmm, double cut_mm, std::optional<int> gyrations, std::optional<std::size_t> particles, Opt diameter_mm,
         const std::vector<std::size_t>& extrapolate_from, bool full_size, const std::string& shape,
         Opt shape_ratio, Opt viscosity_cP, const std::string& lubrication, Opt fam_scale, Opt air_dilation,
         Opt friction, Opt wall_friction, Opt restitution, Opt time_compression, Opt stiffness_reduction,
         Opt dt_fraction, std::uint64_t seed, int replicates, int threads, py::object progress) {
        dem::MixDesign mix;
        mix.gradation = {{}, sieve_mm, percent_passing};
        mix.pb_pct = pb_pct, mix.gsb = gsb, mix.gb = gb, mix.gmm = gmm, mix.coarse_cut_mm = cut_mm;
        dem::GyratorySettings s = full_size ? dem::full_size_settings() : dem::GyratorySettings{};
        if (gyrations) s.gyrations = *gyrations;
        if (particles) {
          // 0 would mean "the default mould" to the library: not what an explicit count asks
          if (*particles < 20) throw mix::InputError(fmt::format("particles {}: use at least 20", *particles));
          s.particles = *particles;
          s.extrapolation = {};
        }
        if (diameter_mm) s.diameter_mm = *diameter_mm;
        if (!extrapolate_from.empty()) {
          s.extrapolation.particles = extrapolate_from;
          std::sort(s.extrapolation.particles.begin(), s.extrapolation.particles.end());
          s.extrapolation.target_diameter_mm = diameter_mm ? *diameter_mm : 150.0;
          s.diameter_mm = 0;
        } else if (full_size && diameter_mm) {
          s.extrapolation.target_diameter_mm = *diameter_mm;
          s.diameter_mm = 0;
        }
        if (shape == "composite") s.shape = dem::Shape::composite;
        else if (shape == "sphere") s.shape = dem::Shape::sphere;
        else throw mix::InputError(fmt::format("shape '{}': use sphere or composite", shape));
        if (lubrication == "fam") s.lubrication = dem::LubricationModel::fam;
        else if (lubrication == "newtonian") s.lubrication = dem::LubricationModel::newtonian;
        else if (lubrication == "none") s.lubrication = dem::LubricationModel::none;
        else throw mix::InputError(fmt::format("lubrication '{}': use fam, newtonian or none", lubrication));
        if (shape_ratio) s.shape_ratio = *shape_ratio;
        if (viscosity_cP) s.viscosity_cP = *viscosity_cP;
        if (fam_scale) s.fam_scale = *fam_scale;
        if (air_dilation) s.air_dilation = *air_dilation;
        if (friction) s.material.friction = *friction;
        if (wall_friction) s.material.wall_friction = *wall_friction;
        if (restitution) s.material.restitution = *restitution;
        if (time_compression) s.time_compression = *time_compression;
        if (stiffness_reduction) s.stiffness_reduction = *stiffness_reduction;
        if (dt_fraction) s.dt_fraction = *dt_fraction;
        s.seed = seed;
        if (threads < 1 || threads > 64) throw mix::InputError("threads must be 1..64");
        s.threads = threads;
        if (replicates < 1) throw mix::InputError(fmt::format("replicates {} must be at least 1", replicates));
        // An exception from the callback (called from the simulating thread, which takes
        // the GIL for it) is kept and raised after the run: it must not cross the
        // engine's parallel regions; later reports are skipped.
        std::exception_ptr callback_failed;
        if (!progress.is_none()) {
          // The copies the library makes hold pointers, not reference counts: they are
          // destroyed without the GIL.
          const py::object* callback = &progress;
          std::exception_ptr* failed = &callback_failed;
          s.progress = [callback, failed](double f, const std::string& phase) {
            py::gil_scoped_acquire locked;
            if (*failed) return;
            try {
              (*callback)(f, phase);
            } catch (...) {
              *failed = std::current_exception();
            }
          };
        }
        dem::mix_volumes(mix);  // validates the mix
        dem::validate_settings(mix, s);
        dem::ReplicateSummary rs;
        {
          py::gil_scoped_release unlocked;
          rs = dem::simulate_replicates(mix, s, replicates);
        }
        if (callback_failed) std::rethrow_exception(callback_failed);
        py::dict d;
        d["gyration"] = rs.gyration;
        d["percent_gmm_mean"] = nums(rs.mean);
        d["percent_gmm_sd"] = nums(rs.stdev);
        d["percent_gmm_min"] = nums(rs.min);
        d["percent_gmm_max"] = nums(rs.max);
        std::vector<double> h(rs.gyration.size(), 0.0), p(rs.gyration.size(), 0.0);
        double loose = 0, init = 0, wall = 0;
        const double nr = double(rs.runs.size());
        for (const auto& run : rs.runs) {
          for (std::size_t i = 0; i < h.size(); ++i) {
            h[i] += run.height_mm[i] / nr;
            p[i] += run.pressure_kPa[i] / nr;
          }
          loose += run.loose_percent_gmm / nr;
          init += run.initial_percent_gmm / nr;
          wall += run.wall_seconds;
        }
        d["height_mm"] = nums(h);
        d["pressure_kPa"] = nums(p);
        d["loose_percent_gmm"] = num(loose);
        d["initial_percent_gmm"] = num(init);
        d["wall_seconds"] = num(wall);
        py::list runs, moulds;
        for (const auto& r : rs.runs) runs.append(run_dict(r));
        for (const auto& r : rs.mould_runs) moulds.append(run_dict(r));
        d["runs"] = runs;
        d["mould_runs"] = moulds;
        py::dict settings;
        settings["replicates"] = replicates, settings["seed"] = seed, settings["threads"] = threads;
        settings["fam_scale"] = s.fam_scale, settings["friction"] = s.material.friction;
        settings["stiffness_reduction"] = s.stiffness_reduction, settings["shape"] = shape;
        settings["lubrication"] = lubrication, settings["extrapolate_from"] = s.extrapolation.particles;
        settings["target_diameter_mm"] =
            s.extrapolation.particles.empty() ? py::object(py::none()) : num(s.extrapolation.target_diameter_mm);
        d["settings"] = settings;
        return d;
      },
      py::arg("sieve_mm"), py::arg("percent_passing"), py::arg("pb_pct"), py::arg("gsb"), py::arg("gb"),
      py::arg("gmm"), py::arg("cut_mm"), py::arg("gyrations"), py::arg("particles"), py::arg("diameter_mm"),
      py::arg("extrapolate_from"), py::arg("full_size"), py::arg("shape"), py::arg("shape_ratio"),
      py::arg("viscosity_cP"), py::arg("lubrication"), py::arg("fam_scale"), py::arg("air_dilation"),
      py::arg("friction"), py::arg("wall_friction"), py::arg("restitution"), py::arg("time_compression"),
      py::arg("stiffness_reduction"), py::arg("dt_fraction"), py::arg("seed"), py::arg("replicates"),
      py::arg("threads"), py::arg("progress"));
}

}  // namespace mixpy
