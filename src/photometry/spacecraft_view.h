// Dimorphos (and Didymos) seen through the dust from a nearby spacecraft: a
// pinhole camera, Lambert surfaces, dust scattering single light and
// dimming the surface by the optical depth in front of it.
#pragma once

#include "dispersion/vec3.h"
#include "photometry/fits_image.h"
#include "photometry/phase_function.h"

#include <vector>

namespace cocoa::photometry
{
  using dispersion::Vec3;

  struct Body
  {
    Vec3   centre;
    double radius = 0;
    double albedo = 0.15; ///< geometric albedo (Lambert sphere: A = 1.5 p)
  };

  struct Camera
  {
    Vec3        position; ///< relative to Dimorphos' centre, body frame [m]
    Vec3        up{0, 0, 1};
    double      field_of_view = 0.036; ///< full width [rad]
    std::size_t pixels        = 512;
  };

  /// The grains of the early snapshot (Dimorphos-centred, body frame).
  struct Grains
  {
    std::vector<Vec3>   r;
    std::vector<double> sigma;     ///< geometric cross-section [m^2]
    std::vector<double> sigma_ext; ///< k_e sigma [m^2]
  };

  struct View
  {
    FitsImage image{1, 1};       ///< I/F: surface dimmed by exp(-tau) plus dust
    FitsImage tau{1, 1};         ///< optical depth in front of the surface
    double    distance      = 0; ///< camera to Dimorphos' centre [m]
    double    phase_deg     = 0; ///< Sun-Dimorphos-camera angle
    double    mean_tau_disk = 0, mean_transmission_disk = 0;
    double    mean_tau_impacted = 0, mean_transmission_impacted = 0;
    double    max_tau = 0;
    /// Sampling (macro-particle) error of mean_tau_disk and
    /// mean_tau_impacted: the bootstrap standard error over the grains,
    /// sqrt(sum c_k^2 - (sum c_k)^2 / n) / pixels, c_k grain k's share of
    /// the pixels' tau sum, n the grains rendered (doc/photometry.md).
    double      sampling_error_tau_disk = 0, sampling_error_tau_impacted = 0;
    std::size_t disk_pixels = 0, impacted_pixels = 0;
    double      pixel_scale_m = 0; ///< at Dimorphos' distance
    /// Direction to the Sun projected on the image: components along the
    /// columns (right) and rows (up), not normalised.
    double sun_right = 0, sun_up = 0;
  };

  /// Render the view. bodies[0] is Dimorphos (the statistics refer to it,
  /// the impacted hemisphere being where the outward normal has a positive
  /// component along @p impact_normal). Each grain is spread over four
  /// pixels (cloud-in-cell). Grains in Dimorphos' cylindrical shadow do not
  /// scatter; dust between the Sun and the surface is not followed.
  View
  render_view(const Camera &cam, const Vec3 &sun, const std::vector<Body> &bodies,
              const Vec3 &impact_normal, const Grains &g, const PhaseFunction &phase,
              double dust_albedo);
} // namespace cocoa::photometry
