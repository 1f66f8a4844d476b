#include "dispersion/ejecta_population.h"

#include "common/error.h"
#include "common/hdf5_file.h"
#include "common/output_directory.h"

#include <cmath>
#include <numeric>

namespace cocoa::dispersion
{
  double
  EjectaPopulation::total_mass() const
  {
    return std::accumulate(mass.begin(), mass.end(), 0.0);
  }

  void
  EjectaPopulation::write(const std::string &path) const
  {
    const std::size_t   n = size();
    std::vector<double> p(3 * n), v(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k)
        {
          p[3 * i + k] = position[i][k];
          v[3 * i + k] = velocity[i][k];
        }
    // Under a temporary name until complete: a signal or a kill during the
    // write leaves no file under the result's name.
    AtomicFile file(path);
    {
      H5Writer h5(file.temp());
      h5.write("mass_kg", mass, "kg");
      h5.write("radius_m", radius, "m");
      h5.write("position_m", p, {n, 3}, "m");
      h5.write("velocity_m_s", v, {n, 3}, "m/s");
      h5.write("launch_time_s", launch_time, "s");
      if (!population.empty())
        h5.write("population", population, "-");
      h5.attribute("grain_density_kg_m3", grain_density);
      h5.attribute("source", source);
      h5.attribute("frame", "Dimorphos body frame: origin at its centre, z along "
                            "the spin axis (mutual-orbit pole), x along its "
                            "orbital velocity at the impact; non-rotating");
      h5.close();
    }
    file.commit();
  }

  EjectaPopulation
  EjectaPopulation::read(const std::string &path,
                         double             body_radius,
                         std::size_t &      moved)
  {
    H5Reader         h5(path);
    EjectaPopulation e;
    const Array      m  = h5.read("mass_kg", 1);
    const std::size_t n = m.size();
    auto need = [&](const std::string &name, std::vector<std::size_t> shape) {
      Array a = h5.read(name, int(shape.size()));
      if (a.shape != shape)
        throw InputError("'" + path + "': dataset '" + name + "' has shape " +
                         (a.shape.size() > 0 ? std::to_string(a.shape[0]) : "?") +
                         (a.shape.size() > 1 ? " x " + std::to_string(a.shape[1]) : "") +
                         "; expected " + std::to_string(shape[0]) +
                         (shape.size() > 1 ? " x 3" : "") +
                         " (one row per macro-particle, as mass_kg).");
      return a;
    };
    if (n == 0)
      throw InputError("'" + path + "' holds no macro-particles (mass_kg is empty).");
    const Array r  = need("radius_m", {n});
    const Array p  = need("position_m", {n, 3});
    const Array v  = need("velocity_m_s", {n, 3});
    const Array tl = need("launch_time_s", {n});
    e.grain_density = h5.number_attribute("grain_density_kg_m3");
    if (!(e.grain_density > 0))
      throw InputError("'" + path + "': attribute grain_density_kg_m3 = " +
                       std::to_string(e.grain_density) + " must be positive.");
    e.source = h5.has_attribute("source") ? h5.string_attribute("source")
                                          : std::string("unknown");
    auto bad = [&](const std::string &name, std::size_t i, const std::string &why) {
      return InputError("'" + path + "': dataset '" + name + "', row " +
                        std::to_string(i) + ": " + why);
    };
    e.population.assign(n, 0.0);
    if (h5.has("population"))
      {
        e.population = need("population", {n}).data;
        for (std::size_t i = 0; i < n; ++i)
          if (e.population[i] != 0 && e.population[i] != 1)
            throw bad("population", i, "0 (lofted dust) or 1 (crater ejecta).");
      }
    moved = 0;
    e.mass        = m.data;
    e.radius      = r.data;
    e.launch_time = tl.data;
    e.position.resize(n);
    e.velocity.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        if (!(e.mass[i] > 0) || !std::isfinite(e.mass[i]))
          throw bad("mass_kg", i, "a mass must be positive and finite.");
        if (!(e.radius[i] > 0) || !std::isfinite(e.radius[i]))
          throw bad("radius_m", i, "a grain radius must be positive and finite.");
        if (!(e.launch_time[i] >= 0) || !std::isfinite(e.launch_time[i]))
          throw bad("launch_time_s", i, "launch times are after the impact (>= 0).");
        e.position[i] = {p.data[3 * i], p.data[3 * i + 1], p.data[3 * i + 2]};
        e.velocity[i] = {v.data[3 * i], v.data[3 * i + 1], v.data[3 * i + 2]};
        for (int k = 0; k < 3; ++k)
          {
            if (!std::isfinite(e.position[i][k]))
              throw bad("position_m", i, "not a finite number.");
            if (!std::isfinite(e.velocity[i][k]))
              throw bad("velocity_m_s", i, "not a finite number.");
          }
        const double ri = norm(e.position[i]);
        if (!(ri > 0))
          throw bad("position_m", i, "the launch point is the body's centre.");
        if (ri < body_radius)
          {
            e.position[i] = (body_radius / ri) * e.position[i];
            ++moved;
          }
      }
    return e;
  }
} // namespace cocoa::dispersion
