// exoleg: the leg as a robot description, URDF or MJCF (MuJoCo), for the robotics tools that
// take one (ros2_control, Gazebo, MoveIt, Pinocchio, MuJoCo). docs/export.md gives the mapping.
//
// Convention of both formats: the leg moves in the world's x-z plane with z up, so the
// standard gravity (0, 0, -g) applies; the joint positions are exoleg's theta1 and theta2 [rad]
// (theta1 = 0: the shank along +x; theta2 = 0: the foot in line with the shank; positive
// angles turn +x toward +z, so both joint axes point along -y); the knee is joint 1, the ankle
// joint 2. exoleg's y becomes the world's z, so the potential energy m g z of each link is the
// model's V (docs/model.md, section 3).
//
// Each moving link carries exactly the model's mass, centre of mass and inertia about the
// centre of mass (LegModel, segment plus exoskeleton hardware), so a rigid-body algorithm
// (CRBA, RNEA) on the file gives M(q), c(q, qd) + G(q) of docs/model.md: k1..k5, h, g1, g2 are
// not written but follow from the links. Numbers are written in the shortest form that reads
// back as the same double, so nothing is rounded.
//
// Desktop only: builds strings (allocates). Not for the control loop or the firmware.
#pragma once

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "exoleg/core/config.hpp"
#include "exoleg/core/error.hpp"
#include "exoleg/core/constants.hpp"
#include "exoleg/model/anthropometry.hpp"
#include "exoleg/model/clinical.hpp"
#include "exoleg/model/leg_model.hpp"

namespace exoleg {

/// The fixed thigh link: it does not move, so it does not enter the dynamics; it is drawn,
/// and its mass is there for the tools that weigh the whole robot.
struct ThighLink {
  double length = 0;         ///< hip to knee [m]; 0: as long as the shank
  double mass = 0;           ///< [kg]; 0: a link without inertial (a frame and a drawing only)
  double inertia = 0;        ///< transverse moment of inertia about its centre of mass [kg m^2]
  double axial_inertia = 0;  ///< moment about its long axis [kg m^2]
};

/// What a robot description needs beyond the LegModel. Defaults: a model-only export (the
/// thigh as a drawing, isotropic link inertias); `robot_description_options(anthropometry)`
/// fills the thigh and the links' axial moments from the subject's truncated cones.
struct RobotDescriptionOptions {
  std::string name = "exoleg_leg";  ///< robot / model name (other than [A-Za-z0-9_-]: '_')
  /// One line of provenance written as an XML comment (e.g. the subject); "--" is rewritten.
  std::string comment;
  /// Joint position limits: the clinical range of motion in the posture (clinical.hpp).
  RangeOfMotion<double> range_of_motion{};
  Posture<double> posture{};  ///< also sets the thigh's direction
  /// Joint speed limits [knee, ankle] [rad/s] (URDF requires one); default: the safety
  /// supervisor's 360 and 600 deg/s (control/safety.hpp).
  Eigen::Vector2d velocity_limit{deg_to_rad(360.0), deg_to_rad(600.0)};
  ThighLink thigh{};
  /// The moment of inertia of the shank and the foot about their long axes [kg m^2]; it never
  /// enters the planar dynamics (both joint axes are parallel and normal to the link), but
  /// every rigid body needs one. Negative: equal to the transverse moment (isotropic).
  Eigen::Vector2d axial_inertia{-1.0, -1.0};
  /// Radii of the drawn cylinders [thigh, shank, foot] [m]; <= 0: a tenth of the length.
  Eigen::Vector3d visual_radius{0.0, 0.0, 0.0};
};

/// The axial moment of inertia [kg m^2] of the truncated cone of eq. 5 (mass m [kg], density
/// rho [kg/m^3], height h [m], radius ratio a = r/R): every thin disc of radius rd and mass dm
/// has the axial moment rd^2 dm / 2, twice its transverse one (perpendicular-axis theorem), so
/// the axial moment is twice eq. 5's first (radial) term:
///   I_axial = m 9m/(10 pi rho h) (1+a+a^2+a^3+a^4)/(1+a+a^2)^2.
inline double cone_axial_inertia(double m, double rho, double h, double a) noexcept {
  const double a2 = a * a;
  const double den = (1 + a + a2) * (1 + a + a2);
  return m * 9 * m / (10 * kPi * rho * h) * (1 + a + a2 + a2 * a + a2 * a2) / den;
}

/// The options of a subject's export: the thigh (Table 1 length and segment mass, eq. 5
/// inertia with the body density, centre of mass at mid-length as for the links, section 2.1)
/// and the axial moments of the shank and foot cones (cone_axial_inertia with the link mass,
/// as eq. 5 uses it), drawn with their mean radii.
inline RobotDescriptionOptions robot_description_options(const Anthropometry<double>& a) {
  RobotDescriptionOptions o;
  const ThighSegment<double>& t = a.thigh;
  const double at = t.radius_distal / t.radius_proximal;
  o.thigh = ThighLink{t.length, t.mass, cone_inertia(t.mass, a.density, t.length, at),
                      cone_axial_inertia(t.mass, a.density, t.length, at)};
  const LinkSegment<double>* links[2] = {&a.shank, &a.foot};
  for (int i = 0; i < 2; ++i) {
    const LinkSegment<double>& l = *links[i];
    o.axial_inertia(i) =
        cone_axial_inertia(l.mass, a.density, l.length, l.radius_distal / l.radius_proximal);
  }
  o.visual_radius << (t.radius_proximal + t.radius_distal) / 2,
      (a.shank.radius_proximal + a.shank.radius_distal) / 2,
      (a.foot.radius_proximal + a.foot.radius_distal) / 2;
  return o;
}

namespace detail::robot_description {

/// The shortest decimal text that reads back as the same double (std::to_chars).
inline std::string num(double v) {
  if (v == 0) v = 0;  // -0 is written as 0
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// "x y z" of three numbers.
inline std::string vec3(double x, double y, double z) {
  return num(x) + " " + num(y) + " " + num(z);
}

/// An XML comment of one line: no "--" (not allowed inside a comment), no line break.
inline std::string comment_text(const std::string& text) {
  std::string s;
  for (const char c : text) {
    if (c == '\n' || c == '\r') {
      s += ' ';
    } else if (c == '-' && !s.empty() && s.back() == '-') {
      s += " -";
    } else {
      s += c;
    }
  }
  if (!s.empty() && s.back() == '-') s += ' ';
  return s;
}

/// The name as written: letters, digits, '_' and '-' kept, anything else '_' (so the file is
/// well-formed XML whatever the caller gave); empty: "exoleg_leg".
inline std::string safe_name(const std::string& n) {
  if (n.empty()) return "exoleg_leg";
  std::string s = n.substr(0, 64);
  for (char& c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return s;
}

/// Everything both writers need, checked once.
struct Links {
  double length[3];         ///< thigh, shank, foot [m]
  double mass[3];           ///< [kg] (thigh 0: no inertial)
  double com[3];            ///< from the proximal joint along the link [m] (thigh: from the knee)
  double inertia[3];        ///< transverse, about the centre of mass [kg m^2]
  double axial_inertia[3];  ///< about the long axis [kg m^2]
  double radius[3];         ///< drawn [m]
  double thigh_angle;       ///< hip-to-knee direction from +x [rad]
  JointLimits<double> limits;
};

inline Result<Links> links(const LegModel<double>& m, const RobotDescriptionOptions& o) noexcept {
  if (Error e = validate(m)) return e;
  if (Error e = validate(o.range_of_motion)) return e;
  if (Error e = check_range("thigh_angle", o.posture.thigh_angle, -kPi, kPi, "rad")) return e;
  if (Error e = check_range("velocity_limit_knee", o.velocity_limit(0), 1e-9, 1e3, "rad/s"))
    return e;
  if (Error e = check_range("velocity_limit_ankle", o.velocity_limit(1), 1e-9, 1e3, "rad/s"))
    return e;
  if (Error e = check_range("thigh.length", o.thigh.length, 0.0, 10.0, "m")) return e;
  if (Error e = check_range("thigh.mass", o.thigh.mass, 0.0, 1000.0, "kg")) return e;
  Links l{};
  const Link<double>* moving[2] = {&m.shank, &m.foot};
  l.length[0] = o.thigh.length > 0 ? o.thigh.length : m.shank.length;
  l.mass[0] = o.thigh.mass;
  l.com[0] = l.length[0] / 2;
  l.inertia[0] = o.thigh.inertia;
  l.axial_inertia[0] = o.thigh.axial_inertia;
  if (o.thigh.mass > 0) {
    if (Error e = check_range("thigh.inertia", o.thigh.inertia, 1e-12, 1000.0, "kg m^2")) return e;
    if (Error e = check_range("thigh.axial_inertia", o.thigh.axial_inertia, 1e-12,
                              2 * o.thigh.inertia, "kg m^2"))
      return e;
  }
  const char* inertia_names[2] = {"shank.inertia", "foot.inertia"};
  const char* axial_names[2] = {"shank.axial_inertia", "foot.axial_inertia"};
  for (int i = 0; i < 2; ++i) {
    const Link<double>& k = *moving[i];
    l.length[i + 1] = k.length;
    l.mass[i + 1] = k.mass;
    l.com[i + 1] = k.com;
    l.inertia[i + 1] = k.inertia;
    if (Error e = check_range(inertia_names[i], k.inertia, 1e-12, 1000.0, "kg m^2")) return e;
    // A rigid body's principal moments obey the triangle inequality: axial <= 2 transverse
    // (MuJoCo rejects others); > 0 so that the inertia matrix is positive definite.
    const double ax = o.axial_inertia(i) < 0 ? k.inertia : o.axial_inertia(i);
    if (Error e = check_range(axial_names[i], ax, 1e-12, 2 * k.inertia, "kg m^2")) return e;
    l.axial_inertia[i + 1] = ax;
  }
  for (int i = 0; i < 3; ++i) {
    const double r = o.visual_radius(i);
    if (Error e = check_range("visual_radius", r, -1e3, 10.0, "m")) return e;
    l.radius[i] = r > 0 ? r : l.length[i] / 10;
  }
  l.thigh_angle = o.posture.thigh_angle;
  l.limits = joint_limits(o.range_of_motion, o.posture);
  return l;
}

inline std::string header(const RobotDescriptionOptions& o, const char* format) {
  std::string s = "<?xml version=\"1.0\"?>\n<!-- exoleg: the 2-DOF knee/ankle leg as ";
  s += format;
  s += " (docs/export.md). x-z plane, z up, joint axes -y, positions theta1, theta2 [rad]. -->\n";
  if (!o.comment.empty()) s += "<!-- " + comment_text(o.comment) + " -->\n";
  return s;
}

/// The links' names and colours (RGBA), thigh, shank, foot.
inline constexpr const char* kLinkNames[3] = {"thigh", "shank", "foot"};
inline constexpr const char* kLinkColours[3] = {"0.6 0.6 0.6 1", "0.2 0.45 0.8 1",
                                                "0.85 0.45 0.15 1"};

/// The body of try_export_urdf, after the header: l from links(m, o).
inline void write_urdf(const LegModel<double>& m, const RobotDescriptionOptions& o,
                       const Links& l, std::string& s) {
  s += "<robot name=\"" + safe_name(o.name) + "\">\n";
  s += "  <link name=\"world\"/>\n";
  s += "  <joint name=\"thigh_fixed\" type=\"fixed\">\n";
  s += "    <parent link=\"world\"/>\n    <child link=\"thigh\"/>\n";
  // The thigh frame sits at the knee with x along the hip-to-knee direction (a turn about -y
  // by thigh_angle is a pitch of -thigh_angle); the thigh lies along -x.
  s += "    <origin xyz=\"0 0 0\" rpy=\"0 " + num(-l.thigh_angle) + " 0\"/>\n";
  s += "  </joint>\n";
  for (int i = 0; i < 3; ++i) {
    // The thigh reaches back from the knee (-x); the shank and foot forward from their joint.
    const double dir = i == 0 ? -1.0 : 1.0;
    s += std::string("  <link name=\"") + kLinkNames[i] + "\">\n";
    if (l.mass[i] > 0) {
      s += "    <inertial>\n";
      s += "      <origin xyz=\"" + vec3(dir * l.com[i], 0, 0) + "\" rpy=\"0 0 0\"/>\n";
      s += "      <mass value=\"" + num(l.mass[i]) + "\"/>\n";
      s += "      <inertia ixx=\"" + num(l.axial_inertia[i]) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" +
           num(l.inertia[i]) + "\" iyz=\"0\" izz=\"" + num(l.inertia[i]) + "\"/>\n";
      s += "    </inertial>\n";
    }
    s += "    <visual>\n";
    // A URDF cylinder lies along its z axis: a pitch of pi/2 lays it along x.
    s += "      <origin xyz=\"" + vec3(dir * l.length[i] / 2, 0, 0) + "\" rpy=\"0 " + num(kPi / 2) +
         " 0\"/>\n";
    s += "      <geometry><cylinder radius=\"" + num(l.radius[i]) + "\" length=\"" +
         num(l.length[i]) + "\"/></geometry>\n";
    s += std::string("      <material name=\"") + kLinkNames[i] + "\"><color rgba=\"" +
         kLinkColours[i] + "\"/></material>\n";
    s += "    </visual>\n";
    s += "  </link>\n";
    if (i == 2) break;
    const char* joint = i == 0 ? "knee" : "ankle";
    const int j = i;  // joint index: 0 knee, 1 ankle
    s += std::string("  <joint name=\"") + joint + "\" type=\"revolute\">\n";
    s += std::string("    <parent link=\"") + kLinkNames[i] + "\"/>\n    <child link=\"" +
         kLinkNames[i + 1] + "\"/>\n";
    // The knee at the thigh frame's origin, turned back to the world's orientation; the ankle
    // at the shank's end.
    const std::string rpy = i == 0 ? "0 " + num(l.thigh_angle) + " 0" : "0 0 0";
    s += "    <origin xyz=\"" + vec3(i == 0 ? 0.0 : l.length[1], 0, 0) + "\" rpy=\"" + rpy +
         "\"/>\n";
    s += "    <axis xyz=\"0 -1 0\"/>\n";
    s += "    <limit lower=\"" + num(l.limits.lower(j)) + "\" upper=\"" + num(l.limits.upper(j)) +
         "\" effort=\"" + num(m.torque_limit(j)) + "\" velocity=\"" + num(o.velocity_limit(j)) +
         "\"/>\n";
    s += "    <dynamics damping=\"" + num(m.friction(j)) + "\" friction=\"0\"/>\n";
    s += "  </joint>\n";
  }
  s += "</robot>\n";
}

/// The body of try_export_mjcf, after the header: l from links(m, o).
inline void write_mjcf(const LegModel<double>& m, const RobotDescriptionOptions& o,
                       const Links& l, std::string& s) {
  s += "<mujoco model=\"" + safe_name(o.name) + "\">\n";
  s += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"false\"/>\n";
  s += "  <option gravity=\"" + vec3(0, 0, -m.gravity) +
       "\" timestep=\"0.001\" integrator=\"RK4\" density=\"0\" viscosity=\"0\" "
       "wind=\"0 0 0\"/>\n";
  s += "  <default>\n";
  s += "    <joint armature=\"0\" frictionloss=\"0\" stiffness=\"0\"/>\n";
  s += "    <geom contype=\"0\" conaffinity=\"0\"/>\n";
  s += "  </default>\n";
  s += "  <worldbody>\n";
  s += "    <light pos=\"0 -3 2\" dir=\"0 1 -0.6\"/>\n";
  // Thigh frame at the knee, x along hip-to-knee: a turn about -y by thigh_angle, i.e. the
  // quaternion (cos(a/2), 0, -sin(a/2), 0).
  const double a = l.thigh_angle;
  const std::string thigh_quat = vec3(std::cos(a / 2), 0, -std::sin(a / 2)) + " 0";
  const std::string back_quat = vec3(std::cos(a / 2), 0, std::sin(a / 2)) + " 0";
  std::string indent = "    ";
  for (int i = 0; i < 3; ++i) {
    const double dir = i == 0 ? -1.0 : 1.0;
    s += indent + "<body name=\"" + kLinkNames[i] + "\" pos=\"" +
         vec3(i == 2 ? l.length[1] : 0.0, 0, 0) + "\"";
    if (i == 0) s += " quat=\"" + thigh_quat + "\"";
    if (i == 1) s += " quat=\"" + back_quat + "\"";
    s += ">\n";
    const std::string in = indent + "  ";
    if (i > 0) {
      const int j = i - 1;
      s += in + "<joint name=\"" + (j == 0 ? "knee" : "ankle") +
           "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 -1 0\" limited=\"true\" range=\"" +
           num(l.limits.lower(j)) + " " + num(l.limits.upper(j)) + "\" damping=\"" +
           num(m.friction(j)) + "\"/>\n";
    }
    if (l.mass[i] > 0) {
      s += in + "<inertial pos=\"" + vec3(dir * l.com[i], 0, 0) + "\" mass=\"" + num(l.mass[i]) +
           "\" diaginertia=\"" + vec3(l.axial_inertia[i], l.inertia[i], l.inertia[i]) + "\"/>\n";
    }
    s += in + "<geom name=\"" + kLinkNames[i] + "\" type=\"capsule\" fromto=\"0 0 0 " +
         vec3(dir * l.length[i], 0, 0) + "\" size=\"" + num(l.radius[i]) + "\" rgba=\"" +
         kLinkColours[i] + "\"/>\n";
    indent += "  ";
  }
  for (int i = 2; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    s += indent + "</body>\n";
  }
  s += "  </worldbody>\n";
  s += "  <actuator>\n";
  for (int j = 0; j < 2; ++j) {
    const std::string lim = num(m.torque_limit(j));
    const char* joint = j == 0 ? "knee" : "ankle";
    s += std::string("    <motor name=\"") + joint + "_motor\" joint=\"" + joint +
         "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"-" + lim + " " + lim +
         "\" forcelimited=\"true\" forcerange=\"-" + lim + " " + lim + "\"/>\n";
  }
  s += "  </actuator>\n";
  s += "</mujoco>\n";
}

/// One description: the model and options checked (links), the header, then the body that
/// `write` (write_urdf, write_mjcf) appends; the first rejected input's Error otherwise.
template <class Write>
Result<std::string> document(const LegModel<double>& m, const RobotDescriptionOptions& o,
                             const char* format, Write&& write) {
  const Result<Links> r = links(m, o);
  if (!r.ok()) return r.error();
  std::string s = header(o, format);
  write(m, o, r.value(), s);
  return s;
}

}  // namespace detail::robot_description

/// The leg as URDF: links world (no inertial) -> fixed joint -> thigh -> revolute `knee` ->
/// shank -> revolute `ankle` -> foot. Each link frame sits at its proximal joint with x along
/// the link; the inertial origin is the centre of mass (com along x), the inertia diagonal
/// (ixx the axial moment, iyy = izz the model's transverse one). `<limit>`: the range of motion
/// [rad], the model's torque limit [N m] as effort, the velocity limit [rad/s];
/// `<dynamics damping>`: the model's viscous friction [N m s/rad]. URDF has no gravity: set
/// the loader's to (0, 0, -model.gravity). Visuals are cylinders; no collision geometry.
inline Result<std::string> try_export_urdf(const LegModel<double>& m,
                                           const RobotDescriptionOptions& o = {}) {
  namespace d = detail::robot_description;
  return d::document(m, o, "URDF", d::write_urdf);
}

/// The leg as MJCF (MuJoCo): worldbody -> thigh (welded, no joint) -> shank (hinge `knee`) ->
/// foot (hinge `ankle`), the same frames and inertials as the URDF (`<inertial pos mass
/// diaginertia>` with inertiafromgeom="false", so the geoms add nothing), hinge `damping` the
/// viscous friction, `range` the range of motion (limited: a constraint only outside it),
/// `armature`, `frictionloss` and `stiffness` 0, no contacts, `<option gravity="0 0 -g">` with
/// no fluid forces, and one `motor` per joint (gear 1, force and control range +- the torque
/// limit [N m]). The integrator is RK4 (the damping explicit, as in exoleg's ODE).
inline Result<std::string> try_export_mjcf(const LegModel<double>& m,
                                           const RobotDescriptionOptions& o = {}) {
  namespace d = detail::robot_description;
  return d::document(m, o, "MJCF", d::write_mjcf);
}

/// The provenance comment of an exported description: the subject, the hardware, friction,
/// gravity and torque limits [SI units], 10 significant digits; `realized_from` names the
/// identified coefficients the leg was realized from (empty: the anthropometric leg).
inline std::string provenance_comment(const Anthropometry<double>& a, const LegModel<double>& m,
                                      const std::string& realized_from = "") {
  auto n = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  std::string s = "exoleg export: ";
  if (!realized_from.empty()) {
    s += "identified coefficients " + realized_from + " realized on the masses of ";
  }
  s += "subject height " + n(a.subject.height) + " m, mass " + n(a.subject.mass) +
       " kg; exoskeleton hardware shank " + n(a.hardware.shank_mass) + " kg, foot " +
       n(a.hardware.foot_mass) + " kg; friction " + n(m.friction(0)) + ", " + n(m.friction(1)) +
       " N m s/rad; gravity " + n(m.gravity) + " m/s^2; torque limit " + n(m.torque_limit(0)) +
       ", " + n(m.torque_limit(1)) + " N m";
  return s;
}

#if EXOLEG_HAS_EXCEPTIONS
/// try_export_urdf, throwing InvalidInput on a rejected model or option.
inline std::string export_urdf(const LegModel<double>& m, const RobotDescriptionOptions& o = {}) {
  return value_or_throw(try_export_urdf(m, o));
}
/// try_export_mjcf, throwing InvalidInput on a rejected model or option.
inline std::string export_mjcf(const LegModel<double>& m, const RobotDescriptionOptions& o = {}) {
  return value_or_throw(try_export_mjcf(m, o));
}
#endif

}  // namespace exoleg
