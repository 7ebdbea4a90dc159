// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/vtsdm/contact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "trackwave/core/error.hpp"
#include "trackwave/core/units.hpp"

namespace trackwave::vtsdm {

// Hertz's normal contact, F = (delta / G)^(3/2).
double HertzForce(double delta_m, double g) { return delta_m > 0 ? std::pow(delta_m / g, 1.5) : 0.0; }
double HertzTangent(double delta_m, double g) { return delta_m > 0 ? 1.5 * std::sqrt(delta_m / g) / g : 0.0; }
double HertzDeflection(double load_n, double g) { return g * std::cbrt(load_n * load_n); }
double HertzStiffnessAt(double load_n, double g) { return 1.5 * std::cbrt(load_n) / g; }

namespace {
// Kalker's table for nu = 0.25: a/b = 0.1 ... 1 (b/a = 0.9 ... 0.1 as a/b = 1.11 ... 10).
constexpr double kAb[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.0 / 0.9, 1.25, 1.0 / 0.7, 1.0 / 0.6,
                          2.0, 2.5, 1.0 / 0.3, 5.0, 10.0};
constexpr double kC11[] = {3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12,
                           4.22, 4.36, 4.54, 4.78, 5.10, 5.57, 6.34, 7.78, 11.7};
constexpr double kC22[] = {2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67,
                           3.81, 3.99, 4.21, 4.50, 4.90, 5.48, 6.40, 8.14, 12.8};
constexpr double kC23[] = {0.47, 0.60, 0.72, 0.82, 0.93, 1.03, 1.14, 1.25, 1.36, 1.47,
                           1.59, 1.75, 1.95, 2.23, 2.62, 3.24, 4.32, 6.63, 14.6};
}  // namespace

KalkerCoefficients KalkerTable(double g) {
  constexpr std::size_t n = std::size(kAb);
  if (!(g >= kAb[0] - 1e-12 && g <= kAb[n - 1] + 1e-12))
    throw NumericalError(fmt::format("Kalker's table covers 0.1 <= a/b <= 10; a/b = {}", g));
  std::size_t i = 0;
  while (i + 2 < n && g > kAb[i + 1]) ++i;
  const double w = (g - kAb[i]) / (kAb[i + 1] - kAb[i]);
  auto lerp = [&](const double* c) { return c[i] + w * (c[i + 1] - c[i]); };
  return {lerp(kC11), lerp(kC22), lerp(kC23)};
}

ContactEllipse HertzEllipse(double curv_a, double curv_b, double load_n, double youngs_pa, double poisson) {
  if (!(curv_a > 0 && curv_b > 0 && load_n > 0 && youngs_pa > 0 && poisson >= 0 && poisson < 0.5))
    throw ConfigError("Hertz ellipse: curvatures, load and E must be positive, 0 <= nu < 0.5");
  const double e_star = youngs_pa / (2 * (1 - poisson * poisson));
  // Johnson, Contact Mechanics (1985), eq. 4.39: with k = minor/major semi-axis and the
  // eccentricity e = sqrt(1 - k^2), B'/A' = (E(e)/k^2 - K(e)) / (K(e) - E(e)) along the major
  // axis, where A' is the smaller relative curvature (the major axis lies along it).
  const double small = std::min(curv_a, curv_b), large = std::max(curv_a, curv_b);
  const double ratio = large / small;
  auto f = [](double k) {
    const double e = std::sqrt(1 - k * k);
    const double kk = std::comp_ellint_1(e), ee = std::comp_ellint_2(e);
    return (ee / (k * k) - kk) / (kk - ee);
  };
  double lo = 1e-4, hi = 1 - 1e-9;  // f decreases from +inf to 1 as k goes to 1
  double k = hi;
  if (ratio > 1 + 1e-9) {
    for (int it = 0; it < 200; ++it) {
      k = 0.5 * (lo + hi);
      (f(k) > ratio ? lo : hi) = k;
    }
  }
  double major;
  if (k >= 1 - 1e-6) {
    major = std::cbrt(3 * load_n / (8 * e_star * small));  // a circle: Hertz's sphere
  } else {
    const double e = std::sqrt(1 - k * k);
    const double kk = std::comp_ellint_1(e), ee = std::comp_ellint_2(e);
    // A' = (p0 b / (E* a^2)) (K - E) / e^2 and P = 2/3 pi a b p0.
    major = std::cbrt(3 * load_n * (kk - ee) / (2 * units::kPi * e_star * small * e * e));
  }
  const double minor = k * major;
  return curv_a <= curv_b ? ContactEllipse{major, minor} : ContactEllipse{minor, major};
}

CreepCoefficients LinearCreepCoefficients(double wheel_radius_m, double wheel_transverse_radius_m,
                                          double rail_crown_radius_m, double load_n, double youngs_pa,
                                          double poisson) {
  // Relative curvatures: rolling direction from the wheel radius (the rail is straight),
  // lateral from the rail crown and the wheel tread (0 = conical tread, no curvature).
  const double a_curv = 0.5 / wheel_radius_m;
  const double b_curv = 0.5 * (1 / rail_crown_radius_m + (wheel_transverse_radius_m > 0 ? 1 / wheel_transverse_radius_m : 0));
  const ContactEllipse el = HertzEllipse(a_curv, b_curv, load_n, youngs_pa, poisson);
  const KalkerCoefficients c = KalkerTable(el.a_m / el.b_m);
  const double g = youngs_pa / (2 * (1 + poisson));
  const double ab = el.a_m * el.b_m;
  return {g * ab * c.c11, g * ab * c.c22, g * std::pow(ab, 1.5) * c.c23, el};
}

}  // namespace trackwave::vtsdm
