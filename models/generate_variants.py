#!/usr/bin/env python3
"""Generates the compensated model variants from the plain arm models (paper Sec. III).

For every models/<arm>_<base>.xml it writes, beside it:
  <arm>_<base>_devices.xml    three reaction wheels + three proof-mass actuators on the base
  <arm>_floating_thrusters.xml six thruster channels on the base (floating bases only)
  <arm>_<base>_balancing.xml  a second, counter-balancing arm on the same base

The arm itself is copied unchanged (same bodies, joints, motors, `mount` site and sensors), so
the plain model is the planner's model of the arm in every variant. Device and counter-arm
parameters are the constants below and are documented in the header of each generated file and
in docs/models.md ("Compensated models").

  python3 models/generate_variants.py          # (re)write the variants
  python3 models/generate_variants.py --check  # exit 1 if any variant is out of date (a ctest)
"""
import pathlib
import sys
import xml.etree.ElementTree as ET

HERE = pathlib.Path(__file__).resolve().parent
ARMS = ["planar3", "planar4", "planar5", "spatial7"]
BASES = ["mounted", "floating"]

# --- momentum-exchange devices (all positions in the base frame, joint 1 at the origin) ---
WHEEL_MASS = 2.0          # kg, rotor
WHEEL_SPIN_INERTIA = 0.1  # kg m^2 about the spin axis (uniform disk of radius 0.316 m)
WHEEL_TRANSVERSE = 0.05   # kg m^2 about the two other axes
WHEEL_MAX_TORQUE = 40.0   # N m (motor ctrlrange)
PM_MASS = 10.0            # kg, proof mass
PM_INERTIA = 0.02         # kg m^2, each axis
PM_STROKE = 0.3           # m, +- range of the slide (hard stop)
PM_MAX_FORCE = 150.0      # N (motor ctrlrange)
DEVICE_Z = -0.35          # the devices sit below the arm's plane
WHEELS = [("x", "1 0 0", "0 -0.35"), ("y", "0 1 0", "-0.35 0"), ("z", "0 0 1", "0 0")]
MASSES = [("x", "1 0 0", "0 0.35"), ("y", "0 1 0", "0.35 0"), ("z", "0 0 1", "0.35 0.35")]

# --- thrusters: three force channels and three couple channels at the base's centre ---
THRUST_MAX = 60.0         # N per force channel
COUPLE_MAX = 60.0         # N m per couple channel (a pair of opposed thrusters)

# --- counter-arm: the arm's link geometry, ARM2_MASS_SCALE times its masses and inertias (a
# heavier arm needs smaller motions to produce the same reactions), facing away from the arm;
# planar: in the arm's plane (a counter-arm in a parallel plane would add moments about x and y
# that no planar arm can cancel); spatial: below the arm ---
ARM2_MASS_SCALE = 3.0
ARM2 = {
    # joint axes, link lengths/masses/inertias (like arm1's links), home pose (rad), ranges (rad)
    "planar": dict(axes=[["0 0 1"], ["0 0 1"], ["0 0 1"]], lengths=[1.0, 1.0, 1.0],
                   masses=[1.0, 1.0, 1.0], inertia="0.001 0.75 0.75",
                   pos="-0.25 0 0", yaw_deg=180,
                   ranges=[(-2.6, 2.6), (0.26, 2.88), (0.26, 2.88)]),
    "spatial": dict(axes=[["0 0 1", "0 1 0", "1 0 0"], ["0 1 0"], ["0 1 0", "0 0 1", "1 0 0"]],
                    lengths=[1.0, 1.0, 0.25], masses=[1.0, 1.0, 2.0],
                    inertia=None, pos="0 0 -0.25", yaw_deg=180,
                    ranges=[(-2.6, 2.6), (-2.0, 2.0), (-2.6, 2.6), (0.26, 2.88),
                            (-2.6, 2.6), (-2.6, 2.6), None]),
}
# The spatial counter-arm's links are not slender rods: with the arm's Ixx = 0.001 its roll
# joints could barely push on the base (a roll joint reacts only through the inertia about its
# own axis), leaving a 7-joint arm with about 6 useful joints and a badly conditioned,
# drifting cancellation. Its links are tubes (Ixx 0.05) and its hand is a balancing mass with an
# isotropic inertia.
SPATIAL_INERTIAS = ["0.05 0.75 0.75", "0.05 0.75 0.75", "1.5 1.5 1.5"]


def fmt(x):
    return f"{x:g}"


def sub(parent, tag, **attrs):
    e = ET.SubElement(parent, tag)
    for k, v in attrs.items():
        e.set(k.rstrip("_"), v)
    return e


def add_imu(base, sensors):
    """Base IMU: the net wrench on a floating base is m a and I alpha + w x I w at its COM."""
    sub(base, "site", name="base_com", pos="0 0 0", size="0.02")
    sub(sensors, "framelinacc", name="base_linacc", objtype="site", objname="base_com")
    sub(sensors, "frameangacc", name="base_angacc", objtype="site", objname="base_com")
    sub(sensors, "frameangvel", name="base_angvel", objtype="site", objname="base_com")


def add_arm_sensors(link1, sensors, floating):
    """The arm's own reaction. Floating: `mount` is already on link1. Mounted: a second pair."""
    if floating:
        return
    sub(link1, "site", name="arm_mount", pos="0 0 0", size="0.02")
    sub(sensors, "force", name="arm_force", site="arm_mount")
    sub(sensors, "torque", name="arm_torque", site="arm_mount")


def add_devices(base, actuators):
    for axis, vec, xy in WHEELS:
        body = sub(base, "body", name=f"wheel_{axis}", pos=f"{xy} {fmt(DEVICE_Z)}")
        sub(body, "joint", name=f"rw_{axis}", type="hinge", pos="0 0 0", axis=vec)
        spin = [WHEEL_TRANSVERSE] * 3
        spin["xyz".index(axis)] = WHEEL_SPIN_INERTIA
        sub(body, "inertial", pos="0 0 0", mass=fmt(WHEEL_MASS),
            diaginertia=" ".join(fmt(v) for v in spin))
        a = [0.0, 0.0, 0.0]
        a["xyz".index(axis)] = 0.03
        sub(body, "geom", name=f"wheel_{axis}_geom", type="cylinder",
            fromto=" ".join(fmt(v) for v in [-a[0], -a[1], -a[2], a[0], a[1], a[2]]),
            size="0.2", rgba="0.25 0.45 0.85 1", contype="0", conaffinity="0")
        mark = [0.0, 0.0, 0.0]
        mark[(("xyz".index(axis)) + 1) % 3] = 0.19
        sub(body, "geom", name=f"wheel_{axis}_mark", type="sphere", size="0.03",
            pos=" ".join(fmt(v) for v in mark), rgba="1 1 1 1", contype="0", conaffinity="0")
        sub(actuators, "motor", name=f"rw_{axis}_motor", joint=f"rw_{axis}", gear="1",
            ctrllimited="true", ctrlrange=f"{fmt(-WHEEL_MAX_TORQUE)} {fmt(WHEEL_MAX_TORQUE)}")
    for axis, vec, xy in MASSES:
        pos = f"{xy} {fmt(DEVICE_Z)}"
        d = [0.0, 0.0, 0.0]
        d["xyz".index(axis)] = PM_STROKE + 0.05
        x, y = (float(v) for v in xy.split())
        sub(base, "geom", name=f"rail_{axis}", type="capsule", size="0.012",
            fromto=" ".join(fmt(v) for v in [x - d[0], y - d[1], DEVICE_Z - d[2],
                                                x + d[0], y + d[1], DEVICE_Z + d[2]]),
            rgba="0.4 0.4 0.45 1", contype="0", conaffinity="0")
        body = sub(base, "body", name=f"mass_{axis}", pos=pos)
        sub(body, "joint", name=f"pm_{axis}", type="slide", pos="0 0 0", axis=vec,
            limited="true", range=f"{fmt(-PM_STROKE)} {fmt(PM_STROKE)}")
        sub(body, "inertial", pos="0 0 0", mass=fmt(PM_MASS),
            diaginertia=" ".join([fmt(PM_INERTIA)] * 3))
        sub(body, "geom", name=f"mass_{axis}_geom", type="box", size="0.06 0.06 0.06",
            rgba="0.85 0.25 0.6 1", contype="0", conaffinity="0")
        sub(actuators, "motor", name=f"pm_{axis}_motor", joint=f"pm_{axis}", gear="1",
            ctrllimited="true", ctrlrange=f"{fmt(-PM_MAX_FORCE)} {fmt(PM_MAX_FORCE)}")


def add_thrusters(base, actuators):
    sub(base, "site", name="thrusters", pos="0 0 0", size="0.04", rgba="1 0.6 0.1 1")
    channels = [("fx", "1 0 0 0 0 0", THRUST_MAX), ("fy", "0 1 0 0 0 0", THRUST_MAX),
                ("fz", "0 0 1 0 0 0", THRUST_MAX), ("mx", "0 0 0 1 0 0", COUPLE_MAX),
                ("my", "0 0 0 0 1 0", COUPLE_MAX), ("mz", "0 0 0 0 0 1", COUPLE_MAX)]
    for name, gear, limit in channels:
        sub(actuators, "general", name=f"thr_{name}", site="thrusters", gear=gear,
            ctrllimited="true", ctrlrange=f"{fmt(-limit)} {fmt(limit)}")


def add_counter_arm(base, actuators, family):
    spec = ARM2[family]
    parent = base
    joint = 0
    for i, (axes, length, mass) in enumerate(zip(spec["axes"], spec["lengths"], spec["masses"])):
        attrs = dict(name=f"arm2_link{i + 1}",
                     pos=spec["pos"] if i == 0 else f"{fmt(spec['lengths'][i - 1])} 0 0")
        if i == 0:
            assert spec["yaw_deg"] == 180  # an exact quaternion: the model round-trips exactly
            attrs["quat"] = "0 0 0 1"
        body = sub(parent, "body", **attrs)
        for axis in axes:
            joint += 1
            limits = spec["ranges"][joint - 1]
            if limits is None:  # a continuous roll joint
                j = sub(body, "joint", name=f"arm2_j{joint}", type="hinge", pos="0 0 0", axis=axis)
            else:
                j = sub(body, "joint", name=f"arm2_j{joint}", type="hinge", pos="0 0 0", axis=axis,
                        limited="true", range=f"{fmt(limits[0])} {fmt(limits[1])}")
            if family == "spatial" and axis == "1 0 0":
                j.set("armature", "0.01")
            sub(actuators, "motor", name=f"arm2_m{joint}", joint=f"arm2_j{joint}", gear="1")
        inertia = (spec["inertia"] or SPATIAL_INERTIAS[i]).split()
        inertia = " ".join(fmt(float(v) * ARM2_MASS_SCALE) for v in inertia)
        sub(body, "inertial", pos=f"{fmt(length / 2)} 0 0", mass=fmt(mass * ARM2_MASS_SCALE),
            diaginertia=inertia)
        sub(body, "geom", name=f"arm2_link{i + 1}_geom", type="capsule",
            fromto=f"0 0 0 {fmt(length)} 0 0", size="0.03", rgba="0.3 0.55 0.8 1",
            contype="0", conaffinity="0")
        parent = body
    return joint


def header(arm, base, variant, source, extra):
    return (f"\n  {arm}_{base}_{variant}.xml (basereact, MuJoCo 2.2.2)\n\n"
            f"  GENERATED by models/generate_variants.py from {source}: do not edit; change the\n"
            f"  generator and rerun it. The arm (bodies base, link1.., joints j1.., motors m1..,\n"
            f"  site mount and its sensors, site ee) is {source} unchanged; see its header.\n\n"
            + extra)


def devices_text(base):
    added = 3 * WHEEL_MASS + 3 * PM_MASS
    text = (
        "  Momentum-exchange devices on the base (paper Sec. III), all below the arm's plane:\n"
        f"    reaction wheels wheel_x/y/z, hinges rw_x/y/z about base x/y/z: rotor {fmt(WHEEL_MASS)} kg,\n"
        f"      spin inertia {fmt(WHEEL_SPIN_INERTIA)} kg m^2, transverse {fmt(WHEEL_TRANSVERSE)} kg m^2,\n"
        f"      motors rw_*_motor limited to +-{fmt(WHEEL_MAX_TORQUE)} N m; the speed limit is a setting\n"
        "      of the base-actuators strategy (a wheel has no speed stop in MJCF).\n"
        f"    proof masses mass_x/y/z, slides pm_x/y/z along base x/y/z: {fmt(PM_MASS)} kg each,\n"
        f"      stroke +-{fmt(PM_STROKE)} m (a hard joint limit), motors pm_*_motor limited to\n"
        f"      +-{fmt(PM_MAX_FORCE)} N.\n"
        f"  Added mass: {fmt(added)} kg (wheels {fmt(3 * WHEEL_MASS)}, proof masses {fmt(3 * PM_MASS)}); the\n"
        "  housings are part of the base.\n")
    return text + measure_text(base)


def measure_text(base):
    if base == "mounted":
        return ("  Measurement: site mount on base reads the total wrench into the station (arm +\n"
                "  devices); site arm_mount on link1 (sensors arm_force, arm_torque) reads the arm's\n"
                "  own reaction, the part the devices must cancel.\n")
    return ("  Measurement: mount on link1 reads the arm's own reaction; the residual, the net wrench\n"
            "  on the base, comes from the base IMU (site base_com at the base COM: framelinacc\n"
            "  base_linacc, frameangacc base_angacc, frameangvel base_angvel).\n")


def generate(arm, base, variant):
    source = f"{arm}_{base}.xml"
    tree = ET.parse(HERE / source)
    root = tree.getroot()
    root.set("model", f"{arm}_{base}_{variant}")
    worldbody = root.find("worldbody")
    base_body = worldbody.find("body[@name='base']")
    link1 = base_body.find("body[@name='link1']")
    actuators = root.find("actuator")
    sensors = root.find("sensor")
    floating = base == "floating"

    if variant == "devices":
        add_devices(base_body, actuators)
        extra = devices_text(base)
    elif variant == "thrusters":
        add_thrusters(base_body, actuators)
        extra = ("  Thrusters on the base (paper Sec. III), site thrusters at the base's centre:\n"
                 f"    general actuators thr_fx/fy/fz: forces along base x/y/z, +-{fmt(THRUST_MAX)} N;\n"
                 f"    thr_mx/my/mz: couples about base x/y/z (opposed thruster pairs), +-{fmt(COUPLE_MAX)} N m.\n"
                 "  Added mass: 0 kg (propellant is not modelled). Floating bases only: MuJoCo applies no\n"
                 "  force from a site actuator on a body without degrees of freedom (a welded base).\n"
                 + measure_text(base))
    else:
        family = "planar" if arm.startswith("planar") else "spatial"
        n2 = add_counter_arm(base_body, actuators, family)
        spec = ARM2[family]
        extra = (f"  Balancing arm (paper Sec. III, Fig. 1): a {n2}-joint counter-arm arm2_link1.. with\n"
                 f"  hinges arm2_j1..arm2_j{n2} and motors arm2_m1.., links like the arm's ({family}) but\n"
                 f"  {fmt(ARM2_MASS_SCALE)} times their masses and inertias, mounted\n"
                 f"  at base ({spec['pos']}) turned {spec['yaw_deg']} deg about z, so it works away from\n"
                 "  the arm. Its joints are limited (ranges below, rad); the elbow-like joints exclude\n"
                 "  the straight, singular configurations:\n    "
                 + ", ".join(f"arm2_j{k + 1} [{fmt(r[0])}, {fmt(r[1])}]" if r else
                             f"arm2_j{k + 1} continuous (hand roll)"
                             for k, r in enumerate(spec["ranges"])) + "\n"
                 f"  Added mass: {fmt(ARM2_MASS_SCALE * sum(spec['masses']))} kg.\n" + measure_text(base))

    add_arm_sensors(link1, sensors, floating)
    if floating:
        add_imu(base_body, sensors)

    # comment first, then the model
    ET.indent(tree, space="  ")
    text = ET.tostring(root, encoding="unicode")
    comment = "<!--" + header(arm, base, variant, source, extra) + "-->\n"
    return comment + text + "\n"


def outputs():
    for arm in ARMS:
        for base in BASES:
            for variant in ["devices", "thrusters", "balancing"]:
                if variant == "thrusters" and base != "floating":
                    continue
                yield HERE / f"{arm}_{base}_{variant}.xml", generate(arm, base, variant)


def main():
    check = "--check" in sys.argv[1:]
    stale = []
    for path, text in outputs():
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(path.name)
        else:
            path.write_text(text)
    if stale:
        print("out of date (run python3 models/generate_variants.py): " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
