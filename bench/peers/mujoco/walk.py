"""MuJoCo on the walking hexapod: the exported tree with a ground plane, a contact sphere at
each foot point and the hip servos as MuJoCo actuators, driven by our CPG's hip targets
(from crates/hexapod-cpg/examples/mujoco_walk_export.rs). Prints, per concept and MuJoCo
timestep, the forward velocity and the positive actuator work per stance over the window
[settle, end] (relative to MuJoCo's own run at the smallest timestep) and the wall time per
simulated second of the mj_step loop.

    python walk.py walk.json [settle s]

The servo law is ours exactly: a `general` actuator with gain k_p and bias (0, −k_p, −k_d),
control q_d + (k_d/k_p) q̇_d, force clamped to ±τ_max, gives τ = clamp(k_p (q_d − q) +
k_d (q̇_d − q̇), ±τ_max). The contact is MuJoCo's (soft constraint, elliptic cone with our
μ), not our spring–damper with regularised Coulomb friction, so the numbers are MuJoCo's
convergence and cost on the same tree, not a comparison of gaits. Not for CI.
"""
import json
import sys
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

STEPS = [2e-3, 1e-3, 5e-4, 2.5e-4, 6.25e-5]


def build(m, h):
    root = ET.fromstring(m["mjcf"])
    opt = root.find("option")
    opt.set("timestep", repr(h))
    opt.set("integrator", "implicitfast")
    opt.set("cone", "elliptic")
    world = root.find("worldbody")
    mu = m["contact"]["friction"]
    ET.SubElement(world, "geom", name="ground", type="plane", size="0 0 1",
                  contype="2", conaffinity="1", friction=f"{mu} 0.005 0.0001")
    bodies = {b.get("name"): b for b in root.iter("body")}
    for k, f in enumerate(m["feet"]):
        ET.SubElement(bodies[f["body"]], "geom", name=f"foot{k}", type="sphere",
                      size="0.002", pos=" ".join(repr(c - (0.002 if i == 2 else 0.0))
                                                for i, c in enumerate(f["point"])),
                      contype="1", conaffinity="2", friction=f"{mu} 0.005 0.0001")
    act = ET.SubElement(root, "actuator")
    s = m["servo"]
    for hip in m["hips"]:
        for j in (hip["lift"], hip["fore_aft"]):
            ET.SubElement(act, "general", joint=j, gaintype="fixed",
                          gainprm=repr(s["kp"]), biastype="affine",
                          biasprm=f"0 {-s['kp']!r} {-s['kd']!r}",
                          forcelimited="true", forcerange=f"{-s['limit']!r} {s['limit']!r}",
                          ctrllimited="false")
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    return model


def controls(m, model, h, n):
    """ctrl per step (n × 12): q_d + (k_d/k_p) q̇_d at the step's start."""
    tg = np.array(m["targets"])
    idx = np.minimum(np.rint(np.arange(n) * h / m["target_dt"]).astype(int), len(tg) - 1)
    s = m["servo"]
    ctrl = np.zeros((n, 12))
    for leg in range(6):
        q = tg[idx, 4 * leg:4 * leg + 4]
        ctrl[:, 2 * leg] = q[:, 0] + s["kd"] / s["kp"] * q[:, 2]
        ctrl[:, 2 * leg + 1] = q[:, 1] + s["kd"] / s["kp"] * q[:, 3]
    return ctrl


def initial(m, model, data):
    pos = np.array(m["pos"])
    qb = model.jnt_qposadr[model.joint("base_free").id]
    data.qpos[qb:qb + 7] = pos[0:7]
    for k, name in enumerate(m["joints"]):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = pos[7 + k]
    data.qvel[:] = 0.0


def simulate(m, h, settle, with_metrics):
    model = build(m, h)
    data = mujoco.MjData(model)
    initial(m, model, data)
    duration = (len(m["targets"]) - 1) * m["target_dt"]
    n = int(round(duration / h))
    ctrl = controls(m, model, h, n)
    dofs = [model.jnt_dofadr[model.joint(j).id]
            for hip in m["hips"] for j in (hip["lift"], hip["fore_aft"])]
    k0 = int(round(settle / h))
    work, x0 = 0.0, None
    t0 = time.perf_counter()
    for i in range(n):
        if i == k0:
            x0 = data.qpos[0]
        data.ctrl[:] = ctrl[i]
        mujoco.mj_step(model, data)
        if with_metrics and i >= k0:
            p = data.actuator_force * data.qvel[dofs]
            work += h * float(np.sum(np.maximum(p, 0.0)))
    wall = time.perf_counter() - t0
    window = duration - settle
    velocity = (data.qpos[0] - x0) / window
    per_stance = work / (2.0 * m["frequency"] * window)
    return velocity, per_stance, wall / duration, data.qpos[2]


def main(path, settle):
    with open(path) as f:
        doc = json.load(f)
    print(f"MuJoCo {mujoco.__version__}, implicitfast, elliptic cone")
    print("model | timestep (ms) | v (m/s) | dv rel | W+/stance (J) | dW rel | "
          "wall s per sim s (mj_step loop) | RTF | final height (m)")
    for m in doc["models"]:
        ref = simulate(m, STEPS[-1], settle, True)
        for h in STEPS:
            v, w, _, z = simulate(m, h, settle, True)
            # timing without the metric bookkeeping, best of three
            cost = min(simulate(m, h, settle, False)[2] for _ in range(3))
            print(f"{m['name']} | {h * 1e3:g} | {v:.5f} | {v / ref[0] - 1:+.2e} | {w:.5f} | "
                  f"{w / ref[1] - 1:+.2e} | {cost:.4f} | {1 / cost:.1f} | {z:.3f}")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(args[0], float(args[1]) if len(args) > 1 else 0.6))
