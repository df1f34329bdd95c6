#!/usr/bin/python3
"""`exoleg export` end to end, with the standard library only (no PyPI; the loaders are
checked in scripts/ci/export.sh):

  - the URDF and the MJCF are well-formed XML (xml.etree);
  - the numbers they carry give exoleg's model: the coefficients of docs/model.md
    (k1 = I1 + I2 + m1 lc1^2 + m2 (L1^2 + lc2^2), k2 = 2 m2 L1 lc2, k3 = k5 = I2 + m2 lc2^2,
    k4 = h = m2 L1 lc2, g1 = (m1 lc1 + m2 L1) g, g2 = m2 lc2 g) recomputed from each file's
    masses, centres of mass, inertias and joint offsets equal `exoleg params --json`'s
    coefficients; the limits are the clinical range of motion, the effort the torque limit, the
    damping the friction, the MJCF's gravity the model's;
  - --output writes what stdout shows;
  - bad input: exit status 2, one line on stderr, nothing on stdout, no file (and an existing
    file left as it was).

Usage: check_export.py EXOLEG WORKDIR
"""
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from cli_checks import Checks, run

check = Checks("check_export")


def close(a, b, tol=1e-13):
    return abs(a - b) <= tol * max(abs(b), 1e-300)


def floats(text):
    return [float(x) for x in text.split()]


def urdf_links(root):
    """{link: (mass, com_x, iyy, ixx, izz)} and {joint: element} of a URDF."""
    links = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        i = inertial.find("inertia").attrib
        links[link.get("name")] = (float(inertial.find("mass").get("value")),
                                   floats(inertial.find("origin").get("xyz"))[0],
                                   float(i["iyy"]), float(i["ixx"]), float(i["izz"]))
    joints = {j.get("name"): j for j in root.findall("joint")}
    return links, joints


def mjcf_links(root):
    links = {}
    joints = {}
    for body in root.iter("body"):
        inertial = body.find("inertial")
        d = floats(inertial.get("diaginertia"))
        links[body.get("name")] = (float(inertial.get("mass")), floats(inertial.get("pos"))[0],
                                   d[1], d[0], d[2], floats(body.get("pos"))[0])
        j = body.find("joint")
        if j is not None:
            joints[j.get("name")] = j
    return links, joints


def coefficients(m1, lc1, I1, m2, lc2, I2, L1, g):
    """docs/model.md, section 3, from the links."""
    return {"k1": I1 + I2 + m1 * lc1 ** 2 + m2 * (L1 ** 2 + lc2 ** 2), "k2": 2 * m2 * L1 * lc2,
            "k3": I2 + m2 * lc2 ** 2, "k4": m2 * L1 * lc2, "k5": I2 + m2 * lc2 ** 2,
            "h": m2 * L1 * lc2, "g1": (m1 * lc1 + m2 * L1) * g, "g2": m2 * lc2 * g}


def check_subject(exe, work, name, subject):
    p = json.loads(run(exe, "params", *subject, "--json").stdout)
    want = p["coefficients"]
    lower = [math.radians(-135), math.radians(40)]
    upper = [0.0, math.radians(110)]
    for fmt in ("urdf", "mjcf"):
        r = run(exe, "export", *subject, "--format", fmt)
        check(r.returncode == 0 and r.stderr == "", f"{name} {fmt}: exit {r.returncode} {r.stderr}")
        try:
            root = ET.fromstring(r.stdout)
        except ET.ParseError as e:
            check(False, f"{name} {fmt}: not well-formed XML: {e}")
            continue
        if fmt == "urdf":
            check(root.tag == "robot", f"{name}: URDF root is {root.tag}")
            links, joints = urdf_links(root)
            L1 = floats(joints["ankle"].find("origin").get("xyz"))[0]
            g = p["gravity"]  # URDF has no gravity: the loader sets it
            for k, jn in enumerate(("knee", "ankle")):
                j = joints[jn]
                lim = j.find("limit").attrib
                check(j.get("type") == "revolute" and j.find("axis").get("xyz") == "0 -1 0",
                      f"{name} urdf {jn}: type/axis")
                check(close(float(lim["lower"]), lower[k]) and
                      close(float(lim["upper"]), upper[k], 1e-300 if upper[k] == 0 else 1e-13),
                      f"{name} urdf {jn}: limits {lim}")
                check(float(lim["effort"]) == p["torque_limit"][k], f"{name} urdf {jn}: effort")
                check(float(j.find("dynamics").get("damping")) == p["friction"][k],
                      f"{name} urdf {jn}: damping")
            check(joints["thigh_fixed"].get("type") == "fixed", f"{name}: thigh not fixed")
        else:
            check(root.tag == "mujoco", f"{name}: MJCF root is {root.tag}")
            links, joints = mjcf_links(root)
            L1 = links["foot"][5]
            g = -floats(root.find("option").get("gravity"))[2]
            check(g == p["gravity"], f"{name} mjcf: gravity {g}")
            check(root.find("compiler").get("inertiafromgeom") == "false",
                  f"{name} mjcf: the geoms would add inertia")
            motors = {m.get("joint"): m for m in root.find("actuator").findall("motor")}
            for k, jn in enumerate(("knee", "ankle")):
                j = joints[jn]
                rng = floats(j.get("range"))
                check(close(rng[0], lower[k]) and abs(rng[1] - upper[k]) <= 1e-13,
                      f"{name} mjcf {jn}: range {rng}")
                check(float(j.get("damping")) == p["friction"][k], f"{name} mjcf {jn}: damping")
                tl = p["torque_limit"][k]
                check(floats(motors[jn].get("forcerange")) == [-tl, tl],
                      f"{name} mjcf {jn}: motor force range")
        m1, lc1, I1 = links["shank"][:3]
        m2, lc2, I2 = links["foot"][:3]
        check(m1 == p["shank"]["mass"] and m2 == p["foot"]["mass"], f"{name} {fmt}: masses")
        check(I1 == p["shank"]["inertia"] and I2 == p["foot"]["inertia"], f"{name} {fmt}: inertias")
        for link in ("thigh", "shank", "foot"):
            _, _, iyy, ixx, izz = links[link][:5]
            check(0 < ixx <= iyy + izz and iyy == izz, f"{name} {fmt} {link}: inertia {ixx} {iyy}")
        got = coefficients(m1, lc1, I1, m2, lc2, I2, L1, g)
        for key, value in want.items():
            check(close(got[key], value, 1e-12), f"{name} {fmt}: {key} = {got[key]} from the file, "
                  f"exoleg params {value}")
        # --output writes the same bytes.
        path = os.path.join(work, f"{name}.{fmt}")
        w = run(exe, "export", *subject, "--format", fmt, "--output", path)
        check(w.returncode == 0 and w.stdout == "" and open(path).read() == r.stdout,
              f"{name} {fmt}: --output differs from stdout")


def check_three_links(exe, work):
    """`exoleg export --links 3`: joints hip, knee, ankle in that order, at the thigh's and the
    shank's end, each link with the mass, centre of mass and inertia of `params --links 3`,
    the AAOS range of motion (hip -30..120 deg of flexion, i.e. theta1 in [-120, 30] deg;
    theta2 in [-135, 0] deg; theta3 in [40, 110] deg), the torque limits and friction."""
    subject = ["--links", "3", "--height", "1.80", "--mass", "80", "--friction", "0.4,0.3,0.2",
               "--torque-limit", "90,60,30"]
    p = json.loads(run(exe, "params", *subject, "--json").stdout)
    lower = [math.radians(-120), math.radians(-135), math.radians(40)]
    upper = [math.radians(30), 0.0, math.radians(110)]
    names = ["hip", "knee", "ankle"]
    for fmt in ("urdf", "mjcf"):
        r = run(exe, "export", *subject, "--format", fmt)
        check(r.returncode == 0 and r.stderr == "", f"3 links {fmt}: exit {r.returncode} {r.stderr}")
        root = ET.fromstring(r.stdout)
        if fmt == "urdf":
            links, joints = urdf_links(root)
            check([j.get("name") for j in root.findall("joint")] == names,
                  f"3 links urdf: joints {list(joints)}")
            offsets = [floats(joints[n].find("origin").get("xyz"))[0] for n in names]
            ranges = [(float(joints[n].find("limit").get("lower")),
                       float(joints[n].find("limit").get("upper"))) for n in names]
            efforts = [float(joints[n].find("limit").get("effort")) for n in names]
            damping = [float(joints[n].find("dynamics").get("damping")) for n in names]
        else:
            links, joints = mjcf_links(root)
            check([j.get("name") for j in root.find("worldbody").iter("joint")] == names,
                  f"3 links mjcf: joints {list(joints)}")
            offsets = [links[b][5] for b in ("thigh", "shank", "foot")]
            ranges = [tuple(floats(joints[n].get("range"))) for n in names]
            motors = {m.get("joint"): m for m in root.find("actuator").findall("motor")}
            efforts = [floats(motors[n].get("forcerange"))[1] for n in names]
            damping = [float(joints[n].get("damping")) for n in names]
        check(offsets == [0.0, p["thigh"]["length"], p["shank"]["length"]],
              f"3 links {fmt}: joint offsets {offsets}")
        for k in range(3):
            check(close(ranges[k][0], lower[k]) and abs(ranges[k][1] - upper[k]) <= 1e-13,
                  f"3 links {fmt} {names[k]}: range {ranges[k]}")
        check(efforts == p["torque_limit"], f"3 links {fmt}: efforts {efforts}")
        check(damping == p["friction"], f"3 links {fmt}: damping {damping}")
        for link in ("thigh", "shank", "foot"):
            m, com, iyy, ixx, izz = links[link][:5]
            check(m == p[link]["mass"] and com == p[link]["com"] and iyy == p[link]["inertia"],
                  f"3 links {fmt} {link}: mass {m}, com {com}, inertia {iyy} against params")
            check(0 < ixx <= iyy + izz and iyy == izz, f"3 links {fmt} {link}: inertia {ixx}")
    r = run(exe, "export", "--links", "3", "--height", "1.8", "--mass", "80", "--format", "urdf",
            "--friction", "0.3,0.3")
    check.rejected(r, "export --links 3 --friction 0.3,0.3")


def check_rejected(exe, work):
    kept = os.path.join(work, "kept.urdf")
    with open(kept, "w") as f:
        f.write("old")
    cases = [
        (["--height", "1.9", "--mass", "90", "--format", "sdf"], None),
        (["--height", "1.9", "--mass", "90"], None),
        (["--height", "9", "--mass", "90", "--format", "urdf"], None),
        (["--height", "1.9", "--mass", "nan", "--format", "mjcf"], None),
        (["--height", "1.9", "--mass", "90", "--format", "urdf", "--friction", "0.3"], None),
        (["--height", "1.9", "--mass", "90", "--format", "urdf", "--torque-limit", "0,15"], None),
        (["--height", "1.9", "--mass", "90", "--format", "urdf", "--exo-mass-foot", "-1"], None),
        (["--height", "1.9", "--mass", "90", "--format", "urdf", "--output",
          os.path.join(work, "no-such-dir", "leg.urdf")], os.path.join(work, "no-such-dir")),
        (["--height", "1.9", "--mass", "90", "--format", "urdf", "--output", work], None),
        (["--height", "1.9", "--mass", "-90", "--format", "urdf", "--output", kept], None),
    ]
    for args, absent in cases:
        r = run(exe, "export", *args)
        check.rejected(r, f"export {' '.join(args)}")
        if absent:
            check(not os.path.exists(absent), f"export {' '.join(args)} created {absent}")
    check(open(kept).read() == "old", "a rejected export changed an existing --output file")
    check.no_temporary_files(work)


def main(argv):
    exe, work = argv[1], argv[2]
    os.makedirs(work, exist_ok=True)
    subjects = [
        ("test1", ["--height", "1.90", "--mass", "90"]),
        ("overrides", ["--height", "1.62", "--mass", "48", "--exo-mass-shank", "0.9",
                       "--exo-mass-foot", "0", "--friction", "0.02,0.9", "--gravity", "1.62",
                       "--torque-limit", "30,8"]),
    ]
    for name, subject in subjects:
        check_subject(exe, work, name, subject)
    check_three_links(exe, work)
    check_rejected(exe, work)
    return check.summary()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
