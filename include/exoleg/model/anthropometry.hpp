// exoleg: subject (height, mass) -> segment parameters of the shank, foot and thigh.
//
// Paper: Velandia, Tibaduiza, Anaya, Robotics 2017, 6, 20, section 2.1, Table 1, eq. 3-5.
// Body density from Drillis & Contini as quoted by Winter, "Biomechanics and Motor Control
// of Human Movement", 4th ed., sec. 4.1. Conventions: docs/model.md.
#pragma once

#include "exoleg/core/config.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/core/constants.hpp"

namespace exoleg {

/// The patient: body height [m] and body mass [kg].
template <class Scalar>
struct Subject {
  Scalar height;  ///< body height H [m], allowed [0.5, 2.5]
  Scalar mass;    ///< body mass MT [kg], allowed [5, 300]
};

/// Exoskeleton hardware carried by each link [kg] (paper section 3.1). The knee motor sits on
/// the thigh, so the shank carries only its structure (0.13 kg); the foot carries the ankle
/// motor with its gear (0.57 kg) and its structure (0.13 kg). Set both to 0 for a bare leg.
template <class Scalar>
struct ExoHardware {
  Scalar shank_mass = Scalar(0.13);  ///< added to link 1 [kg], allowed [0, 20]
  Scalar foot_mass = Scalar(0.70);   ///< added to link 2 [kg], allowed [0, 20]
};

/// One link of the 2-DOF model (a truncated cone, Hanavan model, paper Figure 1).
template <class Scalar>
struct LinkSegment {
  Scalar length;           ///< link length L [m] (Table 1)
  Scalar segment_mass;     ///< mass of the body segment alone [kg] (Table 1)
  Scalar mass;             ///< link mass: segment plus exoskeleton hardware [kg]
  Scalar com;              ///< distance of the centre of mass from the proximal joint [m]
  Scalar inertia;          ///< transverse moment of inertia about the centre of mass [kg m^2]
  Scalar radius_proximal;  ///< radius at the proximal end R [m]
  Scalar radius_distal;    ///< radius at the distal end r [m]
};

/// The thigh: not a link of the 2-DOF model, reported for a 3-link extension.
template <class Scalar>
struct ThighSegment {
  Scalar length;           ///< Lt [m]
  Scalar mass;             ///< segment mass [kg]
  Scalar radius_proximal;  ///< Rt [m]
  Scalar radius_distal;    ///< rt [m]
};

/// Everything Table 1 and eq. 4-5 give for one subject.
template <class Scalar>
struct Anthropometry {
  Subject<Scalar> subject;
  ExoHardware<Scalar> hardware;
  Scalar density;             ///< body density rho [kg/m^3] (eq. 4)
  LinkSegment<Scalar> shank;  ///< link 1, knee to ankle
  LinkSegment<Scalar> foot;   ///< link 2
  ThighSegment<Scalar> thigh;
};

/// Allowed human range (includes children): height [m] and mass [kg].
inline constexpr double kMinHeight = 0.5;
inline constexpr double kMaxHeight = 2.5;
inline constexpr double kMinMass = 5.0;
inline constexpr double kMaxMass = 300.0;
/// Allowed exoskeleton hardware mass per link [kg].
inline constexpr double kMaxHardwareMass = 20.0;

/// Body density [kg/m^3], Drillis & Contini (paper eq. 4; Winter sec. 4.1):
/// rho = 1000 (0.69 + 0.9 c), with the ponderal index c = H / MT^(1/3) [m kg^-1/3].
template <class Scalar>
Scalar body_density(const Scalar& height, const Scalar& mass) noexcept {
  using std::cbrt;
  const Scalar c = height / cbrt(mass);
  return Scalar(1000) * (Scalar(0.69) + Scalar(0.9) * c);
}

/// Distal radius of a truncated cone of mass m, density rho and height h whose proximal radius
/// is k times the distal one (paper eq. 3, solved for r with R = k r):
/// m = rho pi h (R^2 + R r + r^2) / 3  =>  r = sqrt(3 m / (rho pi h (1 + k + k^2))).
template <class Scalar>
Scalar cone_distal_radius(const Scalar& m, const Scalar& rho, const Scalar& h,
                          const Scalar& k) noexcept {
  using std::sqrt;
  const auto pi = Scalar(kPi);
  return sqrt(Scalar(3) * m / (rho * pi * h * (Scalar(1) + k + k * k)));
}

/// Transverse moment of inertia [kg m^2] of a solid truncated cone about its centre of mass
/// (paper eq. 5): mass m [kg], density rho [kg/m^3], height h [m], radius ratio a = r/R.
///   I = m [ 9m/(20 pi rho h) (1+a+a^2+a^3+a^4)/(1+a+a^2)^2
///         + 3h^2/80 (1+4a+10a^2+4a^3+a^4)/(1+a+a^2)^2 ]
/// The paper uses the link mass (segment plus hardware) for m, as exoleg does.
template <class Scalar>
Scalar cone_inertia(const Scalar& m, const Scalar& rho, const Scalar& h, const Scalar& a) noexcept {
  const auto pi = Scalar(kPi);
  const Scalar a2 = a * a;
  const Scalar a3 = a2 * a;
  const Scalar a4 = a3 * a;
  const Scalar den = (Scalar(1) + a + a2) * (Scalar(1) + a + a2);
  const Scalar radial =
      Scalar(9) * m / (Scalar(20) * pi * rho * h) * (Scalar(1) + a + a2 + a3 + a4) / den;
  const Scalar axial = Scalar(3) * h * h / Scalar(80) *
                       (Scalar(1) + Scalar(4) * a + Scalar(10) * a2 + Scalar(4) * a3 + a4) / den;
  return m * (radial + axial);
}

namespace detail {
/// The rest of a moving link once its length, segment mass and radii are set (Table 1): its
/// mass, the segment's plus the hardware's [kg]; the centre of mass at mid-length [m] (as the
/// paper takes it); the transverse inertia of the cone with the link mass (eq. 5, a = r/R),
/// for a body density rho [kg/m^3].
template <class Scalar>
void add_hardware_and_inertia(LinkSegment<Scalar>& link, const Scalar& hardware_mass,
                              const Scalar& rho) noexcept {
  link.mass = link.segment_mass + hardware_mass;
  link.com = link.length / Scalar(2);
  link.inertia =
      cone_inertia(link.mass, rho, link.length, link.radius_distal / link.radius_proximal);
}
}  // namespace detail

/// Checks a subject against the allowed human range; a default (falsy) Error when valid.
template <class Scalar>
Error validate(const Subject<Scalar>& s) noexcept {
  if (Error e = detail::check_range("height", s.height, kMinHeight, kMaxHeight, "m")) return e;
  return detail::check_range("mass", s.mass, kMinMass, kMaxMass, "kg");
}

/// Checks hardware masses: finite, in [0, kMaxHardwareMass] kg.
template <class Scalar>
Error validate(const ExoHardware<Scalar>& hw) noexcept {
  if (Error e = detail::check_range("exo_mass_shank", hw.shank_mass, 0.0, kMaxHardwareMass, "kg"))
    return e;
  return detail::check_range("exo_mass_foot", hw.foot_mass, 0.0, kMaxHardwareMass, "kg");
}

/// Segment parameters for a subject (paper Table 1, eq. 3-5), without validation.
/// Call `try_anthropometry` unless the inputs were validated already.
template <class Scalar>
Anthropometry<Scalar> anthropometry_unchecked(const Subject<Scalar>& s,
                                              const ExoHardware<Scalar>& hw) noexcept {
  using std::sqrt;
  Anthropometry<Scalar> a{};
  a.subject = s;
  a.hardware = hw;
  const Scalar H = s.height;
  const Scalar MT = s.mass;
  const Scalar rho = body_density(H, MT);
  a.density = rho;

  // Shank (Table 1, "Leg"): L1 = 0.246 H, 0.0465 MT, R1 = 1.54 r1.
  auto& sh = a.shank;
  sh.length = Scalar(0.246) * H;
  sh.segment_mass = Scalar(0.0465) * MT;
  sh.radius_distal = cone_distal_radius(sh.segment_mass, rho, sh.length, Scalar(1.54));
  sh.radius_proximal = Scalar(1.54) * sh.radius_distal;
  detail::add_hardware_and_inertia(sh, hw.shank_mass, rho);

  // Foot (Table 1): L2 = 0.152 H, 0.0145 MT, R2 = 0.5 * 0.039 H, r2 = 0.77 R2.
  auto& ft = a.foot;
  ft.length = Scalar(0.152) * H;
  ft.segment_mass = Scalar(0.0145) * MT;
  ft.radius_proximal = Scalar(0.5) * Scalar(0.039) * H;
  ft.radius_distal = Scalar(0.77) * ft.radius_proximal;
  detail::add_hardware_and_inertia(ft, hw.foot_mass, rho);

  // Thigh (Table 1): Lt = 0.245 H, 0.1 MT, Rt = 1.53 rt.
  auto& th = a.thigh;
  th.length = Scalar(0.245) * H;
  th.mass = Scalar(0.1) * MT;
  th.radius_distal = cone_distal_radius(th.mass, rho, th.length, Scalar(1.53));
  th.radius_proximal = Scalar(1.53) * th.radius_distal;
  return a;
}

/// Segment parameters for a subject, or the first input error (non-throwing path).
template <class Scalar>
Result<Anthropometry<Scalar>> try_anthropometry(
    const Subject<Scalar>& s, const ExoHardware<Scalar>& hw = ExoHardware<Scalar>{}) noexcept {
  if (Error e = validate(s)) return e;
  if (Error e = validate(hw)) return e;
  return anthropometry_unchecked(s, hw);
}

#if EXOLEG_HAS_EXCEPTIONS
/// Segment parameters for a subject; throws InvalidInput naming the field, value and range.
template <class Scalar>
Anthropometry<Scalar> anthropometry(const Subject<Scalar>& s,
                                    const ExoHardware<Scalar>& hw = ExoHardware<Scalar>{}) {
  return value_or_throw(try_anthropometry(s, hw));
}
#endif

}  // namespace exoleg
