#pragma once
/// \file
/// \brief `contact_law: hertz_mindlin`: Hertz's normal force with Tsuji's damping and Mindlin's
/// tangential stiffness with a Coulomb limit (Tsuji, Tanaka & Ishida 1992, Powder Technol. 71).
///
///     F_n = max( k s^(3/2) + alpha(eps) sqrt(m* k) s^(1/4) ds/dt, 0 ),  k = (4/3) E* sqrt(R*)
///     K_t = 8 G* sqrt(R* s),  F_t = F_t,prev - K_t ds_t, |F_t| <= mu F_n
///     1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,  1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j,
///     G = E / (2 (1 + nu)),  1/R* = 1/R_i + 1/R_j,  R = d/2 (a wall: R and m infinite).
///
/// A polyhedron's radius of curvature is taken as half its sieve size (what a sphere of that
/// size has); its contacts are Hertzian in form only. alpha(eps) is the damping that gives the
/// restitution eps on this law's own equation of motion, solved once per pair (tsuji_damping):
/// in units of the impact's own overlap and time scales the motion is x'' = -max(x^(3/2) + alpha
/// x^(1/4) x', 0) for every velocity and mass, so the restitution does not depend on either.
///
/// History: the elastic part of F_n of the previous step (`normal_force`) and its overlap. The
/// elastic force follows F_el = min(k s^(3/2), F_el,prev + (3/2) k s^(1/2) ds): on the Hertz
/// curve it is the curve itself (the curve is convex, so the tangent step never lies below it);
/// a fragment's contact, which starts at zero force at its current overlap (spec section 3),
/// rebuilds along the curve's local slope until it meets it. The Hertz quantities that depend on
/// the overlap (damping, K_t, the stored energy) then take the overlap s_e = (F_el / k)^(2/3) of
/// the curve at that force. The tangential force has no damping of its own.

#include <cmath>

#include "core/Material.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ConvexContact.hpp"
#include "kernels/laws/ContactSide.hpp"

namespace oredem {

struct HertzMindlin {
  /// \brief The constants of one contact of sides \p i and \p j.
  struct Constants {
    double e_star = 0, g_star = 0, r_star = 0, m_star = 0;
    double k = 0;  ///< (4/3) E* sqrt(R*), N/m^(3/2)
  };

  /// \brief (1 - nu^2) / E of a side: its share of the contact's compliance.
  KOKKOS_INLINE_FUNCTION static double compliance(const ContactSide& s) { return (1 - s.poisson * s.poisson) / s.young; }

  KOKKOS_INLINE_FUNCTION static Constants constants(const ContactSide& i, const ContactSide& j) {
    Constants c;
    c.e_star = 1.0 / (compliance(i) + compliance(j));
    const double gi = i.young / (2 * (1 + i.poisson)), gj = j.young / (2 * (1 + j.poisson));
    c.g_star = 1.0 / ((2 - i.poisson) / gi + (2 - j.poisson) / gj);
    const double ri = 0.5 * i.size, rj = 0.5 * j.size;
    c.r_star = i.wall ? rj : j.wall ? ri : ri * rj / (ri + rj);
    c.m_star = reduced_mass(i, j);
    c.k = (4.0 / 3.0) * c.e_star * math::sqrt(c.r_star);
    return c;
  }

  /// \brief The overlap on the Hertz curve at which it carries \p f_el: (f_el / k)^(2/3).
  KOKKOS_INLINE_FUNCTION static double curve_overlap(double f_el, double k) {
    const double r = math::cbrt(f_el / k);
    return r * r;
  }

  /// \brief The force on side j of a contact of geometry \p g, \p v_rel the velocity of j's
  /// surface relative to i's at the contact point; updates the history \p h.
  KOKKOS_INLINE_FUNCTION static Vec3 force(const ContactGeometry& g, const Vec3& v_rel, const ContactSide& i,
                                           const ContactSide& j, const MaterialPairProperties& props, double dt,
                                           ContactHistory& h) {
    const Constants c = constants(i, j);
    const Vec3 n = g.normal;
    const double s = g.spring_overlap();
    double f_el = 0, s_e = 0;
    if (s > 0) {
      const double root = math::sqrt(s);
      const double curve = c.k * s * root;
      const double along = h.normal_force + 1.5 * c.k * root * (s - h.overlap);
      if (curve <= along) {
        f_el = curve;
        s_e = s;
      } else if (along > 0) {
        f_el = along;
        s_e = curve_overlap(along, c.k);
      }
    }
    double fn = 0;
    if (f_el > 0) {
      const double s_rate = -dot(v_rel, n);  // > 0 while the bodies approach
      fn = math::max(f_el + props.damping * math::sqrt(c.m_star * c.k) * math::sqrt(math::sqrt(s_e)) * s_rate, 0.0);
    }
    const double kt = 8.0 * c.g_star * math::sqrt(c.r_star * s_e);
    return tangential_force_and_history(g, v_rel, dt, kt, fn, f_el, props, h);
  }

  /// \brief Side \p own's share of the elastic energy of the contact: the Hertz energy at its
  /// elastic force, (2/5) F_el s_e, split between the sides by their compliance (each surface's
  /// approach is proportional to its (1 - nu^2) / E).
  KOKKOS_INLINE_FUNCTION static void add_stored_energy(const ContactHistory& h, const ContactSide& own,
                                                       const ContactSide& other, const MaterialPairProperties&,
                                                       StoredEnergySum& sum) {
    if (!(h.normal_force > 0)) return;
    const Constants c = constants(own, other);
    const double share = compliance(own) / (compliance(own) + compliance(other));
    sum.energy += share * 0.4 * h.normal_force * curve_overlap(h.normal_force, c.k);
  }

  /// \brief The Rayleigh time of a particle side, pi R sqrt(rho / G) / (0.1631 nu + 0.8766): the
  /// time a surface wave takes across it. It does not depend on the impact velocity, which the
  /// Hertz contact time does (t_c ~ v^(-1/5)).
  KOKKOS_INLINE_FUNCTION static double rayleigh_time(const ContactSide& s) {
    const double g = s.young / (2 * (1 + s.poisson));
    return math::pi * 0.5 * s.size * math::sqrt(s.density / g) / (0.1631 * s.poisson + 0.8766);
  }

  /// \brief The timestep of a contact of sides \p i and \p j: 3 / N_load of the shorter Rayleigh
  /// time of its particle sides (0.2 t_R at the default N_load = 15, the usual choice for a Hertz
  /// law: about 10-15 steps per contact at 10 m/s). The reduced mass plays no part.
  KOKKOS_INLINE_FUNCTION static double critical_timestep(const ContactSide& i, const ContactSide& j, double,
                                                         const MaterialPairProperties&, int loading_steps) {
    const double t = i.wall ? rayleigh_time(j) : j.wall ? rayleigh_time(i) : math::min(rayleigh_time(i), rayleigh_time(j));
    return 3.0 * t / loading_steps;
  }

  /// \brief The restitution this law gives with damping ratio \p alpha: the rebound speed over
  /// the impact speed of x'' = -max(x^(3/2) + alpha x^(1/4) x', 0), x(0) = 0, x'(0) = 1 (RK4,
  /// 20000 steps over the undamped contact's duration; the end located between two steps).
  static double restitution_of_damping(double alpha) {
    const double tc = 2.9432751843247047;  // undamped contact time in these units: 2 (2/5) B(2/5, 1/2)
    const int steps = 20000;
    const double h = tc / steps;
    auto acc = [alpha](double x, double v) {
      if (x <= 0) return 0.0;
      const double f = x * std::sqrt(x) + alpha * std::sqrt(std::sqrt(x)) * v;
      return f > 0 ? -f : 0.0;
    };
    double x = 0, v = 1;
    for (int n = 0; n < 100 * steps; ++n) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (n > 0 && xn <= 0) {
        // The overlap closes within this step: the speed there, linearly between the two ends.
        const double w = x / (x - xn);
        return -(v + w * (vn - v));
      }
      x = xn;
      v = vn;
    }
    return 0;  // still in contact after 100 contact times: as good as no rebound
  }

  /// \brief Tsuji's damping ratio alpha that gives restitution \p eps (0 < eps <= 1) on this law:
  /// bisection of restitution_of_damping, which falls with alpha, to 1e-10.
  static double tsuji_damping(double eps) {
    if (eps >= 1) return 0;
    double lo = 0, hi = 1;
    while (restitution_of_damping(hi) > eps) hi *= 2;
    while (hi - lo > 1e-10 * hi) {
      const double mid = 0.5 * (lo + hi);
      (restitution_of_damping(mid) > eps ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

}  // namespace oredem
