#!/usr/bin/env python3
"""Writes models/wam/leader.urdf and models/wam/follower.urdf from the published WAM tables.

The URDFs are the source of truth for each arm's rigid-body model; this script is their
provenance: every number below is from libbarrett's config/wam4.conf / config/wam7w.conf,
the Barrett manual or the haptic-wrist gravity calibration (docs/models.md), or derived from
those in the comments. Run it again after changing a number and commit both outputs.

Frame layout. Link i's frame is DH frame i (standard DH, T_i = Rz(theta_i) Tz(d_i) Tx(a_i)
Rx(alpha_i)). URDF rotates a child *after* its joint origin, so each DH row becomes a
revolute joint `wam_j<i>` (identity origin, axis z of frame i-1) into a massless frame link
`wam_j<i>_out`, followed by a fixed joint `wam_link<i>_dh` carrying Tz(d) Tx(a) Rx(alpha)
into `wam_link<i>`, which holds the libbarrett inertial of link i.

Inertia sign convention: libbarrett lists each link's inertia as a matrix about the COM; we
take its off-diagonal entries as the inertia *tensor* entries (URDF's ixy = -sum m x y), i.e.
copied unchanged. cdsousa/wam7_dyn_ident's CAD file has the opposite sign; the difference is
2-4 % of the diagonal (wam.md).
"""
import math
import os
import sys

# DH rows: (alpha, a, d) per joint; theta is the joint angle.
DH = [
    (-math.pi / 2, 0.0, 0.0),
    (math.pi / 2, 0.0, 0.0),
    (-math.pi / 2, 0.045, 0.55),
    (math.pi / 2, -0.045, 0.0),
    (-math.pi / 2, 0.0, 0.30),
    (math.pi / 2, 0.0, 0.0),
    (0.0, 0.0, 0.0609),
]
# Joint limits [rad] (Barrett manual, Table 6). J4's upper stop is listed as "3.1 (180 deg)";
# we take 180 deg = pi, since the home pose (J4 = 3.13) rests inside it on the real arm.
LIMITS = [(-2.6, 2.6), (-2.0, 2.0), (-2.8, 2.8), (-0.9, math.pi), (-4.76, 1.24), (-1.6, 1.6), (-3.0, 3.0)]
# Effort limits [N m]: continuous joint torques J1-J4 (derived in wam.md); J5-J7 are not
# published in our sources, so they take libbarrett's default wrist control-signal limit.
EFFORT = [63.0, 84.0, 50.0, 27.0, 5.0, 5.0, 5.0]
# Velocity limits [rad/s]: the safety board faults above 1.5 m/s at a point 350 mm beyond the
# elbow; with that point up to ~0.75 m from the shoulder axes, 2 rad/s keeps J1-J4 below it.
# The wrist has no published figure; 3 rad/s is a software limit of ours.
VELOCITY = [2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0]

# Inertials (libbarrett, Sept 2008): mass [kg], COM [m], (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) about the COM.
LINK1 = (10.7677, (-4.43e-3, 121.89e-3, -0.66e-3),
         (0.13488033, 0.11328369, 0.09046330, -2.13041e-3, -1.2485e-4, 6.8555e-4))
LINK2 = (3.8749, (-2.37e-3, 31.06e-3, 15.42e-3),
         (0.02140958, 0.01377875, 0.01558906, 2.7172e-4, 2.461e-5, -1.8192e-3))
LINK3 = (1.8023, (-38.26e-3, 207.51e-3, 0.03e-3),
         (0.05911077, 0.00324550, 0.05927043, -2.49612e-3, 7.38e-6, -1.767e-5))
LINK4_4DOF = (1.0651, (10.95e-3, -0.03e-3, 140.54e-3),
              (0.01848577, 0.01891658, 0.00197517, 2.19e-6, -1.60868e-3, 5.15e-6))
LINK4_7DOF = (2.17266212, (5.53408e-3, 0.06822e-3, 119.27695e-3),
              (0.01067491, 0.01058659, 0.00282036, 4.503e-5, -1.35557e-3, -1.1002e-4))
LINK5 = (0.35655692, (0.05483e-3, 28.86286e-3, 1.48493e-3),
         (3.7112e-4, 1.9434e-4, 3.8209e-4, -8e-8, -3e-8, -1.613e-5))
LINK6 = (0.40915886, (-0.05923e-3, -16.86123e-3, 24.19052e-3),
         (5.4889e-4, 2.3846e-4, 4.5133e-4, 1.9e-7, -1.0e-7, -4.430e-5))
LINK7 = (0.07548270, (0.14836e-3, 0.07252e-3, -3.35185e-3),
         (3.911e-5, 3.877e-5, 7.614e-5, 1.9e-7, 0.0, 0.0))

# Haptic wrist of the leader, a rigid mass on link 4. Its mass is not published; its effect is
# (gravity calibration, kg m, DH frames): mu2_z 4.0629 against 1.374 bare, and
# mu4 (-0.5683, -0.0085, 1.2729) against (-0.0169, -0.0001, 0.1786) bare. libbarrett's
# calibrated model lumps everything beyond joint j at the origin of frame j+1, so
#   delta mu2_z = m_w * d3        ->  m_w = (4.0629 - 1.374) / 0.55
#   delta mu4   = m_w * c_w       ->  c_w = delta mu4 / m_w   (COM in frame 4)
WRIST_MASS = (4.0629 - 1.374) / 0.55
WRIST_COM = tuple((lead - bare) / WRIST_MASS for lead, bare in
                  zip((-0.5683, -0.0085, 1.2729), (-0.0169, -0.0001, 0.1786)))
# Its inertia is not published either: taken as a solid box 0.12 x 0.12 x 0.20 m (x, y, z) of
# that mass, about its COM. Gravity does not see it; the identification of issue 3 does.
_BOX = (0.12, 0.12, 0.20)
WRIST_INERTIA = (WRIST_MASS / 12 * (_BOX[1] ** 2 + _BOX[2] ** 2),
                 WRIST_MASS / 12 * (_BOX[0] ** 2 + _BOX[2] ** 2),
                 WRIST_MASS / 12 * (_BOX[0] ** 2 + _BOX[1] ** 2), 0.0, 0.0, 0.0)

J1_HEIGHT = 0.346  # J1 axis above the mounting surface [m]
TOOL_PLATE_4DOF = 0.36  # tool plate beyond frame 4 along z4 [m] (wam4.conf)

LEADER_COLOR = "0.85 0.45 0.10 1"   # orange
FOLLOWER_COLOR = "0.15 0.45 0.85 1"  # blue
JOINT_COLOR = "0.25 0.25 0.25 1"


def f(x):
    return repr(float(x))


def v(xs):
    return " ".join(f(x) for x in xs)


class Urdf:
    def __init__(self, name, color):
        self.name = name
        self.color = color
        self.out = [f'<?xml version="1.0"?>', f'<robot name="{name}">']

    def material(self):
        self.out.append(f'  <material name="{self.name}_shell"><color rgba="{self.color}"/></material>')
        self.out.append(f'  <material name="{self.name}_joint"><color rgba="{JOINT_COLOR}"/></material>')

    def link(self, name, inertial=None, shapes=()):
        self.out.append(f'  <link name="{name}">')
        if inertial:
            m, c, (ixx, iyy, izz, ixy, ixz, iyz) = inertial
            self.out.append('    <inertial>')
            self.out.append(f'      <origin xyz="{v(c)}" rpy="0 0 0"/>')
            self.out.append(f'      <mass value="{f(m)}"/>')
            self.out.append(f'      <inertia ixx="{f(ixx)}" ixy="{f(ixy)}" ixz="{f(ixz)}" '
                            f'iyy="{f(iyy)}" iyz="{f(iyz)}" izz="{f(izz)}"/>')
            self.out.append('    </inertial>')
        for kind, xyz, rpy, geom, mat in shapes:
            for tag in ("visual", "collision"):
                self.out.append(f'    <{tag}>')
                self.out.append(f'      <origin xyz="{v(xyz)}" rpy="{v(rpy)}"/>')
                self.out.append(f'      <geometry><{kind} {geom}/></geometry>')
                if tag == "visual":
                    self.out.append(f'      <material name="{self.name}_{mat}"/>')
                self.out.append(f'    </{tag}>')
        self.out.append('  </link>')

    def joint(self, name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), limit=None):
        self.out.append(f'  <joint name="{name}" type="{kind}">')
        self.out.append(f'    <parent link="{parent}"/>')
        self.out.append(f'    <child link="{child}"/>')
        self.out.append(f'    <origin xyz="{v(xyz)}" rpy="{v(rpy)}"/>')
        if kind == "revolute":
            lo, hi, effort, vel = limit
            self.out.append('    <axis xyz="0 0 1"/>')
            self.out.append(f'    <limit lower="{f(lo)}" upper="{f(hi)}" effort="{f(effort)}" velocity="{f(vel)}"/>')
        self.out.append('  </joint>')

    def text(self):
        return "\n".join(self.out + ["</robot>", ""])


def cyl(radius, length, xyz, rpy=(0, 0, 0), mat="shell"):
    return ("cylinder", xyz, rpy, f'radius="{radius}" length="{length}"', mat)


def sph(radius, xyz, mat="joint"):
    return ("sphere", xyz, (0, 0, 0), f'radius="{radius}"', mat)


def box(size, xyz, mat="shell"):
    return ("box", xyz, (0, 0, 0), f'size="{v(size)}"', mat)


# Simple shapes per link, in that link's DH frame. At the zero pose the arm points straight up.
HALF_PI = math.pi / 2
SHAPES = {
    1: [cyl(0.09, 0.20, (0, 0.10, 0), (HALF_PI, 0, 0), mat="joint")],    # shoulder housing, below J2 (+y1 points down)
    2: [sph(0.10, (0, 0, 0))],                                           # shoulder
    3: [cyl(0.045, 0.50, (-0.045, 0.25, 0), (HALF_PI, 0, 0)),           # upper arm, along +y3 to the shoulder
        sph(0.06, (0, 0, 0))],                                           # elbow
    4: [cyl(0.04, 0.28, (0, 0, 0.16))],                                  # forearm along z4
    5: [sph(0.05, (0, 0, 0))],
    6: [cyl(0.035, 0.08, (0, 0, 0.02))],
    7: [cyl(0.045, 0.02, (0, 0, -0.01), mat="joint")],
}


def write_arm(path, name, color, dof_links, link4, leader):
    u = Urdf(name, color)
    u.material()
    u.link("wam_mount", shapes=[box((0.30, 0.30, 0.02), (0, 0, 0.01), mat="joint")])
    # Base: J1 axis (frame 0) is J1_HEIGHT above the mount.
    u.joint("wam_base_mount", "fixed", "wam_mount", "wam_base", xyz=(0, 0, J1_HEIGHT))
    u.link("wam_base", shapes=[cyl(0.10, J1_HEIGHT - 0.02, (0, 0, -(J1_HEIGHT - 0.02) / 2 - 0.0), mat="joint")])
    inertials = {1: LINK1, 2: LINK2, 3: LINK3, 4: link4, 5: LINK5, 6: LINK6, 7: LINK7}
    parent = "wam_base"
    for i in range(1, dof_links + 1):
        alpha, a, d = DH[i - 1]
        lo, hi = LIMITS[i - 1]
        u.joint(f"wam_j{i}", "revolute", parent, f"wam_j{i}_out",
                limit=(lo, hi, EFFORT[i - 1], VELOCITY[i - 1]))
        u.link(f"wam_j{i}_out")
        u.joint(f"wam_link{i}_dh", "fixed", f"wam_j{i}_out", f"wam_link{i}", xyz=(a, 0, d), rpy=(alpha, 0, 0))
        u.link(f"wam_link{i}", inertial=inertials[i], shapes=SHAPES[i])
        parent = f"wam_link{i}"
    if leader:
        u.joint("haptic_wrist_mount", "fixed", "wam_link4", "haptic_wrist")
        u.link("haptic_wrist",
               inertial=(WRIST_MASS, WRIST_COM, WRIST_INERTIA),
               shapes=[box(_BOX, WRIST_COM)])
        u.joint("wam_tool_plate", "fixed", "wam_link4", "wam_tool", xyz=(0, 0, TOOL_PLATE_4DOF))
        u.link("wam_tool")
    else:
        u.joint("wam_tool_plate", "fixed", "wam_link7", "wam_tool")
        u.link("wam_tool")
    header = (f"<!-- Generated by scripts/gen_wam_urdf.py; edit the script, not this file.\n"
              f"     Link frames are standard-DH frames (libbarrett); inertials about the COM in the\n"
              f"     link frame, off-diagonals taken as tensor entries (see the script). -->\n")
    text = u.text().replace('<?xml version="1.0"?>\n', '<?xml version="1.0"?>\n' + header, 1)
    with open(path, "w") as out:
        out.write(text)


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models", "wam")
    if len(sys.argv) > 1:
        root = sys.argv[1]
    os.makedirs(root, exist_ok=True)
    write_arm(os.path.join(root, "leader.urdf"), "wam4_haptic_leader", LEADER_COLOR, 4, LINK4_4DOF, True)
    write_arm(os.path.join(root, "follower.urdf"), "wam7_follower", FOLLOWER_COLOR, 7, LINK4_7DOF, False)
    print(f"haptic wrist: m = {WRIST_MASS:.4f} kg, COM in frame 4 = "
          f"({WRIST_COM[0]:.4f}, {WRIST_COM[1]:.4f}, {WRIST_COM[2]:.4f}) m")


if __name__ == "__main__":
    main()
