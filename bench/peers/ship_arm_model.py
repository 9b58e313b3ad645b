"""The 6-DOF ship + arm of SPEC 2.1 (Sec 2.5.1) as a Pinocchio model.

The same tree as `lacs_multibody`'s ship arm (crates/plants/src/mount.rs `ship_base` with the
arm of crates/plants/src/ship_arms.rs, and the multibody benchmark's `ship_arm`): surge x_b along
w1 and heave z_b along w3 (massless prismatic frames), roll φ_b about w2 carrying the hull
(mass m_ship at the origin, moments J_ship), then joint A at d_A b1: q3 about its third axis, q1
about the first axis, q2 about the first axis of link 1 at L1 along its third axis; homogeneous
cylinders of radius L/5 from the joint along the third axis, tip mass m_e at L2 on link 2.
Gravity (0, 0, −9.81). Pinocchio's configuration order is the tree order
[x_b, z_b, φ_b, q3, q1, q2].
"""

import numpy as np
import pinocchio as pin

L1, L2, M1, M2, ME, D_A = 0.25, 0.2, 6.0, 4.0, 5.0, 3.0
M_SHIP, J_SHIP = 1e5, 1.25e5
G = 9.81

#: plant order [q1, q2, q3, phi_b, x_b, z_b] -> tree (Pinocchio) index
PLANT_TO_TREE = [4, 5, 3, 2, 0, 1]


def cylinder_z(mass, radius, length):
    """Solid cylinder along the body's third axis from 0 to length (inertia about its COM)."""
    it = mass * (3.0 * radius**2 + length**2) / 12.0
    ia = 0.5 * mass * radius**2
    return pin.Inertia(mass, np.array([0.0, 0.0, 0.5 * length]), np.diag([it, it, ia]))


def ship_arm():
    """The Pinocchio model of the ship-mounted arm."""
    model = pin.Model()
    model.gravity.linear = np.array([0.0, 0.0, -G])
    eye = pin.SE3.Identity()
    jx = model.addJoint(0, pin.JointModelPX(), eye, "x_b")
    jz = model.addJoint(jx, pin.JointModelPZ(), eye, "z_b")
    jphi = model.addJoint(jz, pin.JointModelRY(), eye, "phi_b")
    model.appendBodyToJoint(
        jphi, pin.Inertia(M_SHIP, np.zeros(3), np.diag([J_SHIP] * 3)), eye
    )
    j3 = model.addJoint(
        jphi, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([D_A, 0.0, 0.0])), "q3"
    )
    j1 = model.addJoint(j3, pin.JointModelRX(), eye, "q1")
    model.appendBodyToJoint(j1, cylinder_z(M1, L1 / 5.0, L1), eye)
    j2 = model.addJoint(
        j1, pin.JointModelRX(), pin.SE3(np.eye(3), np.array([0.0, 0.0, L1])), "q2"
    )
    tip = pin.Inertia(ME, np.array([0.0, 0.0, L2]), np.zeros((3, 3)))
    model.appendBodyToJoint(j2, cylinder_z(M2, L2 / 5.0, L2) + tip, eye)
    return model
