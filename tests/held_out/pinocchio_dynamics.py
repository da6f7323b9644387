"""The held-out check of dhgen's dynamics: Pinocchio's RNEA, CRBA, gravity torques, and the
derivatives of its RNEA and ABA.

Reads a JSON request on stdin and prints one JSON answer on stdout. Called by
`tests/it/held_out.rs`; nothing in dhgen is used here, only numbers.

A request lists robots. Each is either

- `{"kind": "dh", "convention": "standard" | "modified", "gravity": [gx, gy, gz],
  "joints": [{"type", "a", "alpha", "d", "theta", "mass", "com", "inertia", "motor",
  "viscous", "coulomb"}], "states": [...]}`: a DH table at numbers (`theta` and `d` are the
  offsets the joint variable adds to), each link's inertial data in its DH link frame
  (`inertia` is `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the centre of mass); Pinocchio's model is
  built here from the table; or
- `{"kind": "urdf", "path", "joints": [names], "states": [...]}`: Pinocchio reads the URDF
  itself; the named joints take the state, every other joint stays at its neutral value.

Each state is `{"q", "qd", "qdd"}`. The answer holds, for each robot and state, `tau`,
`gravity`, `mass_matrix`, `d_tau_dq` and `d_tau_dqd` (`computeRNEADerivatives`, with the
friction's: viscous on the diagonal of the second, Coulomb's constant), and, where the model's
joints are the chain's (no joint left at rest), the forward dynamics' derivatives at the torque
that gives `qdd`: `d_qdd_dq`, `d_qdd_dqd` and `d_qdd_dtau` (`computeABADerivatives`, the
viscous friction's `-Minv diag(viscous)` added to the second).
"""

import json
import sys

import numpy as np
import pinocchio as pin


def rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def se3(rotation=None, translation=(0.0, 0.0, 0.0)):
    r = np.eye(3) if rotation is None else rotation
    return pin.SE3(r, np.array(translation, dtype=float))


def dh_row(convention, joint):
    """A DH row as (fixed part before the joint's motion, fixed part after it).

    Standard: T = Rz(theta + q) Tz(d) Tx(a) Rx(alpha) for a revolute joint, with d + q for a
    prismatic one. Modified: T = Rx(alpha) Tx(a) Rz(theta + q) Tz(d). The joint moves about or
    along the z axis between the two parts.
    """
    a, alpha, d, theta = joint["a"], joint["alpha"], joint["d"], joint["theta"]
    revolute = joint["type"] == "revolute"
    if convention == "standard":
        before = se3(rot_z(theta)) if revolute else se3(rot_z(theta), (0.0, 0.0, d))
        after_d = se3(None, (0.0, 0.0, d)) if revolute else se3()
        after = after_d * se3(None, (a, 0.0, 0.0)) * se3(rot_x(alpha))
    else:
        before = se3(rot_x(alpha)) * se3(None, (a, 0.0, 0.0)) * se3(rot_z(theta))
        if not revolute:
            before = before * se3(None, (0.0, 0.0, d))
        after = se3(None, (0.0, 0.0, d)) if revolute else se3()
    return before, after


def dh_model(robot):
    model = pin.Model()
    model.gravity = pin.Motion(np.array(robot["gravity"] + [0.0, 0.0, 0.0], dtype=float))
    parent, placement = 0, se3()
    motor, viscous, coulomb = [], [], []
    for i, joint in enumerate(robot["joints"]):
        before, after = dh_row(robot["convention"], joint)
        kind = pin.JointModelRZ() if joint["type"] == "revolute" else pin.JointModelPZ()
        parent = model.addJoint(parent, kind, placement * before, "q%d" % (i + 1))
        xx, yy, zz, xy, xz, yz = joint["inertia"]
        tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)
        body = pin.Inertia(joint["mass"], np.array(joint["com"], dtype=float), tensor)
        model.appendBodyToJoint(parent, body, after)
        placement = after
        motor.append(joint["motor"])
        viscous.append(joint["viscous"])
        coulomb.append(joint["coulomb"])
    model.armature = np.array(motor, dtype=float)
    index = list(range(model.nv))
    return model, index, index, np.array(viscous), np.array(coulomb)


def urdf_model(robot):
    model = pin.buildModelFromUrdf(robot["path"])
    joints = [model.joints[model.getJointId(name)] for name in robot["joints"]]
    for name, joint in zip(robot["joints"], joints):
        if joint.nv != 1:
            raise SystemExit("joint %s has %d degrees of freedom" % (name, joint.nv))
    return model, [j.idx_q for j in joints], [j.idx_v for j in joints], None, None


def configuration(model, joints_q, nq_of, q):
    """Pinocchio's configuration vector: the chain's joints at q, the rest neutral. A
    continuous joint is stored as (cos, sin)."""
    out = pin.neutral(model)
    for iq, nq, value in zip(joints_q, nq_of, q):
        if nq == 2:
            out[iq], out[iq + 1] = np.cos(value), np.sin(value)
        else:
            out[iq] = value
    return out


def answer(robot):
    build = dh_model if robot["kind"] == "dh" else urdf_model
    model, iq, iv, viscous, coulomb = build(robot)
    data = model.createData()
    by_v = {model.joints[j].idx_v: model.joints[j].nq for j in range(1, model.njoints)}
    nq_of = [by_v[v] for v in iv]
    results = []
    for state in robot["states"]:
        q = configuration(model, iq, nq_of, state["q"])
        qd, qdd = np.zeros(model.nv), np.zeros(model.nv)
        qd[iv], qdd[iv] = state["qd"], state["qdd"]
        tau = pin.rnea(model, data, q, qd, qdd).copy()
        if viscous is not None:
            tau += viscous * qd + coulomb * np.sign(qd)
        gravity = pin.computeGeneralizedGravity(model, data, q).copy()
        mass = pin.crba(model, data, q).copy()
        mass = np.triu(mass) + np.triu(mass, 1).T
        dtau_dq, dtau_dv, _ = pin.computeRNEADerivatives(model, data, q, qd, qdd)
        dtau_dq, dtau_dv = dtau_dq.copy(), dtau_dv.copy()
        if viscous is not None:
            dtau_dv += np.diag(viscous)
        result = {
            "tau": tau[iv].tolist(),
            "gravity": gravity[iv].tolist(),
            "mass_matrix": mass[np.ix_(iv, iv)].tolist(),
            "d_tau_dq": dtau_dq[np.ix_(iv, iv)].tolist(),
            "d_tau_dqd": dtau_dv[np.ix_(iv, iv)].tolist(),
        }
        if model.nv == len(iv):
            # Pinocchio's ABA has no friction: at the torque without it, qdd is the state's.
            free = pin.rnea(model, data, q, qd, qdd).copy()
            ddq_dq, ddq_dv, minv = (x.copy() for x in pin.computeABADerivatives(model, data, q, qd, free))
            minv = np.triu(minv) + np.triu(minv, 1).T
            if viscous is not None:
                ddq_dv -= minv @ np.diag(viscous)
            result["d_qdd_dq"] = ddq_dq[np.ix_(iv, iv)].tolist()
            result["d_qdd_dqd"] = ddq_dv[np.ix_(iv, iv)].tolist()
            result["d_qdd_dtau"] = minv[np.ix_(iv, iv)].tolist()
        results.append(result)
    return results


def main():
    request = json.load(sys.stdin)
    out = {"pinocchio": pin.__version__, "robots": [answer(r) for r in request["robots"]]}
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
