"""Assembles the hydraulic quadruped from the leg model with `dm_control.mjcf`.

The robot file ``models/hydraulic_quadruped/hydraulic_quadruped.xml`` is
*generated* by `robot_xml` (``python -m legsim.tools.quadruped_model --write``)
and committed; a test checks that the committed file is what this code
produces. Generated rather than assembled at load time so that the robot is
one plain MJCF file (loads in any MuJoCo viewer, without dm_control; a
change to the leg shows up as a diff of the robot) while no line of it is
typed by hand.

Each leg is ``models/hydraulic_leg/hydraulic_leg.xml`` read afresh and changed
before it is attached (namescope ``FL``, ``FR``, ``HL``, ``HR``):

* the rail joint, its clamp (equality) and the key frame go; the carriage
  becomes the **hip link** (``FL/hip``, 5.07 kg) and gets the abduction
  hinge ``FL/haa_joint`` about the leg's x axis at its origin;
* the thigh (with the shank, both cylinders and the foot) moves out to the
  leg plane, ``LEG_PLANE_OFFSET`` from the abduction axis, and with it the
  hip cylinder's base pin;
* the abduction cylinder ``FL/haa_cylinder`` is a spatial tendon from a pin
  on the trunk (a site of the leg's worldbody, which lands on the attachment
  frame, welded to the trunk) to a pin on a lever of the hip link: the whole
  HDU and coupling path of the hip and knee cylinders, unchanged;
* legs on the "mirrored" side have every y coordinate of the additions
  negated (the planar leg is symmetric in y), and hind legs are attached on
  a frame turned by 180 deg about z, so that every leg keeps the leg model's
  own joint conventions in its own frame (a rotation, not a reflection:
  nothing in the leg changes handedness).

Every number is sourced in ``models/hydraulic_quadruped/README.md``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

TRUNK_MASS = 83.07
"""HyQReal2 trunk with the hydraulic power unit [kg]."""
TRUNK_BOX = (0.90, 0.35, 0.24)
"""Trunk visual and inertia box, length x width x height [m] (ours, see README)."""
HIP_MASS = 5.07
"""HyQReal2 hip link [kg]."""
HIP_X, HIP_Y = 0.4042, 0.1005
"""Abduction axes in the trunk frame [m] (HyQReal2)."""
LEG_PLANE_OFFSET = 0.1636
"""Leg plane (hip flexion joint) from the abduction axis, outward [m] (HyQReal2)."""
HAA_RANGE = (math.radians(-42.0), math.radians(23.0))
"""Abduction range [rad] (HyQReal2: -42 .. +23 deg; positive moves the foot outward)."""
HAA_LEVER = 0.06
"""Abduction lever radius on the hip link [m] (ours)."""
HAA_RETRACTED_LENGTH = 0.12
"""Abduction cylinder pin-to-pin length retracted [m] (ours)."""
HAA_STROKE = 0.08
"""Abduction cylinder stroke [m] (HyQ's 0.08 m, as the leg's)."""
STANDING_HEIGHT = 0.4938562
"""Hip axis above the ground at the leg's ``home`` key [m] (the leg's rail value)."""


@dataclass(frozen=True)
class LegMount:
    """Where one leg is attached.

    Attributes:
        name: Namescope (``FL``, ``FR``, ``HL``, ``HR``).
        x: Abduction axis x in the trunk frame [m].
        y: Abduction axis y in the trunk frame [m].
        hind: Attached on a frame turned 180 deg about z.
        side: +1 if outward is the leg frame's +y, -1 if -y (y additions negated).
    """

    name: str
    x: float
    y: float
    hind: bool
    side: int

    @property
    def sign(self) -> np.ndarray:
        """Leg frame -> trunk frame, a diagonal rotation (x, y, z signs)."""
        return np.array([-1.0, -1.0, 1.0]) if self.hind else np.ones(3)


LEGS = (
    LegMount("FL", HIP_X, HIP_Y, False, 1),
    LegMount("FR", HIP_X, -HIP_Y, False, -1),
    LegMount("HL", -HIP_X, HIP_Y, True, -1),
    LegMount("HR", -HIP_X, -HIP_Y, True, 1),
)
"""The four legs: front left, front right, hind left, hind right."""


def haa_mid() -> float:
    """Middle of the abduction range [rad]: the lever is perpendicular to the cylinder there."""
    return 0.5 * (HAA_RANGE[0] + HAA_RANGE[1])


def haa_pins() -> tuple[np.ndarray, np.ndarray]:
    """Abduction pins of a leg with outward +y: rod pin on the hip link, base pin on the trunk.

    At the middle of the range the lever points inward (-y) and the cylinder
    stands vertically above the rod pin, half a stroke beyond retracted, so
    that abduction (a positive angle, the lever end moving down) lengthens
    the cylinder: a positive moment arm, as on the hip and knee.

    Returns:
        (rod pin in the hip link's frame, base pin in the trunk-fixed frame) [m].
    """
    a = -haa_mid()  # turn the mid-range lever back to the zero angle
    rod = np.array([0.0, -HAA_LEVER * math.cos(a), -HAA_LEVER * math.sin(a)])
    base = np.array([0.0, -HAA_LEVER, HAA_RETRACTED_LENGTH + 0.5 * HAA_STROKE])
    return rod, base


def _vec(v) -> str:
    return " ".join(f"{float(x):.6g}" for x in v)


def _leg(mount: LegMount):
    """One leg: the leg model, changed as the module docstring says."""
    from dm_control import mjcf

    from legsim.rigs.leg.model import model_path

    leg = mjcf.from_path(str(model_path()))
    leg.model = mount.name
    leg.find("joint", "rail").remove()
    leg.find("equality", "carriage_hold").remove()
    for k in list(leg.keyframe.all_children()):
        k.remove()
    s = float(mount.side)
    hip = leg.find("body", "carriage")
    hip.name = "hip"
    hip.pos = [0.0, 0.0, 0.0]
    hip.inertial.remove()
    hip.find("geom", "carriage").remove()
    d = s * LEG_PLANE_OFFSET
    hip.add("inertial", pos=[0.0, 0.5 * d, 0.0], mass=HIP_MASS,
            diaginertia=[0.012, 0.006, 0.012])
    hip.add("joint", name="haa_joint", type="hinge", axis=[s, 0.0, 0.0], range=list(HAA_RANGE),
            dclass=leg.default.find("default", "hydraulic_leg"))
    hip.add("geom", name="hip_link", dclass=leg.find("default", "visual"), type="capsule",
            fromto=[0.0, 0.0, 0.0, 0.0, d, 0.0], size=[0.04], material="trunk")
    thigh = hip.find("body", "thigh")
    thigh.pos = [0.0, d, 0.0]
    for name in ("hip_cyl_base",):
        site = hip.find("site", name)
        site.pos = [site.pos[0], d, site.pos[2]]
    bracket = hip.find("geom", "hip_cyl_bracket")
    bracket.pos = [bracket.pos[0], d, bracket.pos[2]]
    rod, base = haa_pins()
    rod[1] *= s
    base[1] *= s
    pin = leg.find("default", "pin")
    hip.add("geom", name="haa_lever", dclass=leg.find("default", "visual"), type="capsule",
            fromto=[0.0, 0.0, 0.0, *rod], size=[0.014], material="link")
    hip.add("site", name="haa_cyl_rod", dclass=pin, pos=rod)
    leg.worldbody.add("site", name="haa_cyl_base", dclass=pin, pos=base)
    ten = leg.tendon.add("spatial", name="haa_cylinder", width=0.012, rgba=[0.6, 0.65, 0.7, 1])
    ten.add("site", site="haa_cyl_rod")
    ten.add("site", site="haa_cyl_base")
    leg.actuator.add("general", name="haa_cylinder", tendon="haa_cylinder", gaintype="fixed",
                     gainprm=[1], biastype="none", ctrllimited="false")
    leg.custom.add("numeric", name="haa_cylinder_retracted_length", data=[HAA_RETRACTED_LENGTH])
    leg.custom.add("numeric", name="haa_cylinder_stroke", data=[HAA_STROKE])
    leg.sensor.add("tendonpos", name="haa_cylinder_length", tendon="haa_cylinder")
    leg.sensor.add("tendonvel", name="haa_cylinder_velocity", tendon="haa_cylinder")
    return leg


def assemble():
    """The quadruped as an `mjcf.RootElement`: trunk, free joint, four legs, keys."""
    from dm_control import mjcf

    root = mjcf.RootElement(model="hydraulic_quadruped")
    root.compiler.angle = "radian"
    root.compiler.autolimits = True
    root.option.timestep = 1e-4
    root.option.integrator = "implicitfast"
    root.asset.add("material", name="trunk", rgba=[0.3, 0.3, 0.32, 1])
    trunk = root.worldbody.add("body", name="trunk", pos=[0.0, 0.0, STANDING_HEIGHT])
    trunk.add("freejoint", name="root")
    lx, ly, lz = TRUNK_BOX
    k = TRUNK_MASS / 12.0
    trunk.add("inertial", pos=[0.0, 0.0, 0.0], mass=TRUNK_MASS,
              diaginertia=[k * (ly**2 + lz**2), k * (lx**2 + lz**2), k * (lx**2 + ly**2)])
    trunk.add("geom", name="trunk", type="box", size=[0.5 * lx, 0.5 * ly, 0.5 * lz],
              pos=[0.0, 0.0, 0.0], material="trunk", contype=2, conaffinity=0, group=2,
              density=0)  # collides with the floor (conaffinity 3), not with the feet
    trunk.add("site", name="imu", pos=[0.0, 0.0, 0.0], size=[0.01])
    for m in LEGS:
        site = trunk.add("site", name=f"{m.name}_mount", pos=[m.x, m.y, 0.0],
                         quat=[0.0, 0.0, 0.0, 1.0] if m.hind else [1.0, 0.0, 0.0, 0.0],
                         size=[0.005], group=4)
        site.attach(_leg(m))
    root.sensor.add("framequat", name="imu_quat", objtype="site", objname="imu")
    root.sensor.add("gyro", name="imu_gyro", site="imu")
    root.sensor.add("accelerometer", name="imu_accel", site="imu")
    _home_key(root)
    return root


def home_qpos() -> np.ndarray:
    """``home``: trunk level at the leg's standing height, each leg at the leg's home [-]."""
    q = [0.0, 0.0, STANDING_HEIGHT, 1.0, 0.0, 0.0, 0.0]
    for _ in LEGS:
        q += [0.0, 0.9, -1.8]
    return np.array(q)


def _home_key(root) -> None:
    root.keyframe.add("key", name="home", qpos=home_qpos())


def robot_xml() -> str:
    """The robot file's text (what ``hydraulic_quadruped.xml`` must hold)."""
    head = ("<!--\n  GENERATED by the command: python -m legsim.tools.quadruped_model (write),\n"
            "  from "
            "models/hydraulic_leg/hydraulic_leg.xml (legsim/rigs/quadruped/assembly.py).\n"
            "  Do not edit: change the leg or the assembly and regenerate.\n-->\n")
    return head + flatten_names(assemble().to_xml_string(precision=8, zero_threshold=1e-12))


def flatten_names(xml: str) -> str:
    """dm_control's namescopes (``FL/knee_joint``) as plain names (``FL_knee_joint``).

    dm_control reserves ``/`` and cannot read its own attached output back;
    the robot file is loaded through it (`legsim.sim.model`), so the scopes
    become prefixes: ``FL/`` -> ``FL_``, the attachment frame ``FL/`` ->
    ``FL``, and the root's empty default class ``/`` goes.
    """
    xml = xml.replace('<default class="/"/>\n', "").replace(' class="/"', "")
    xml = re.sub(r'"(FL|FR|HL|HR)/"', r'"\1"', xml)
    return re.sub(r"\b(FL|FR|HL|HR)/", r"\1_", xml)
