//! Write the MJCF of the hexapod's three leg concepts (and of a tree with rotated joint frames,
//! oblique axes and prismatic joints) with seeded random states and our joint-space dynamics
//! as JSON, for the independent check against MuJoCo in `bench/peers/mujoco/` (`compare.py`
//! loads each MJCF in MuJoCo and compares its mass matrix and accelerations).
//!
//! ```text
//! cargo run --release -p hexapod-cpg --example mujoco_export -- [out.json] [states per model]
//! ```
//!
//! Without a path the JSON goes to standard output. Per model: `name`, `mjcf` (the document
//! of `Multibody::to_mjcf`), `floating`, `nv` and, per joint body `i`, the MJCF joint name.
//! Per state: position `pos` and velocity `vel` in our coordinates (base position
//! `[p_WB, q_WB (w, x, y, z)]`, base velocity the body twist `(ω_B; v_B)` in base
//! coordinates), our mass matrix `mass_matrix` (CRBA) and the accelerations `acc` (ABA)
//! under the joint springs and dampers only (`passive_torques`: no servo torques, no contact,
//! no external wrench). `compare.py` maps them to MuJoCo's `qpos`, `qvel`, `qacc` and `M`.

use std::io::Write;

use hexapod_cpg::{
    Base, Body, Hexapod, JointKind, JointSpring, LegConcept, Multibody, RigidInertia,
    mjcf_joint_name,
};
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};
use serde_json::{Value, json};

/// Timestep written into the documents (MuJoCo's default); it does not enter `mj_forward`.
const TIMESTEP: f64 = 0.002;

/// The workspace's seeded generator (uniform numbers in [−1, 1) by `symmetric`).
use phs_core::rng::SeededRng as Rng;

/// A branched tree of revolute and prismatic joints with rotated frames and oblique axes.
fn oblique_tree(floating: bool) -> Result<Multibody, hexapod_cpg::Error> {
    let link = |parent: usize, kind: JointKind, axis: Vector3<f64>, at: Vector3<f64>, e: f64| {
        Ok::<_, hexapod_cpg::Error>(Body {
            parent,
            kind,
            axis: Unit::new_normalize(axis),
            placement: Isometry3::from_parts(
                Translation3::from(at),
                UnitQuaternion::from_euler_angles(0.1 * e, -0.2, 0.3 * e),
            ),
            inertia: RigidInertia::new(
                0.2 + 0.05 * e,
                Vector3::new(0.01, -0.02, -0.05),
                Matrix3::new(3e-4, 1e-5, 0.0, 1e-5, 3.5e-4, -2e-5, 0.0, -2e-5, 2e-4),
            )?,
            spring: JointSpring::new(0.3 * e, 0.01 * e, 0.05 * e)?,
        })
    };
    let base = if floating {
        Base::Floating(RigidInertia::cuboid(
            3.0,
            Vector3::new(0.3, 0.2, 0.08),
            Vector3::new(0.01, 0.0, 0.0),
        )?)
    } else {
        Base::Fixed
    };
    let r = JointKind::Revolute;
    let p = JointKind::Prismatic;
    Multibody::new(
        base,
        vec![
            link(0, r, Vector3::z(), Vector3::new(0.15, 0.1, 0.0), 1.0)?,
            link(
                1,
                r,
                Vector3::new(1.0, 0.2, 0.0),
                Vector3::new(0.0, 0.05, 0.0),
                2.0,
            )?,
            link(
                2,
                p,
                Vector3::new(0.2, 0.1, -1.0),
                Vector3::new(0.0, 0.0, -0.1),
                3.0,
            )?,
            link(0, r, Vector3::y(), Vector3::new(-0.15, -0.1, 0.0), 4.0)?,
            link(
                4,
                p,
                Vector3::new(1.0, 0.0, 0.3),
                Vector3::new(0.0, 0.0, -0.1),
                5.0,
            )?,
            link(
                5,
                r,
                Vector3::new(0.3, -0.5, 1.0),
                Vector3::new(0.05, 0.0, -0.1),
                6.0,
            )?,
        ],
        Vector3::new(0.0, 0.0, -hexapod_cpg::STANDARD_GRAVITY),
    )
}

/// A random state: base within 1 m in any orientation, revolute joints within ±0.6 rad,
/// prismatic within ±2 cm, velocities of O(1).
fn random_state(mb: &Multibody, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = mb
        .bodies()
        .iter()
        .map(|b| match b.kind {
            JointKind::Revolute => 0.6 * rng.symmetric(),
            JointKind::Prismatic => 0.02 * rng.symmetric(),
        })
        .collect();
    let axis = Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()) * 3.0;
    let x_wb = Isometry3::from_parts(
        Translation3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
        UnitQuaternion::from_scaled_axis(axis),
    );
    (mb.position(&x_wb, &q), rng.symmetric_vec(mb.nv(), 2.0))
}

fn state_json(mb: &Multibody, rng: &mut Rng) -> Result<Value, hexapod_cpg::Error> {
    let (pos, vel) = random_state(mb, rng);
    let nj = mb.bodies().len();
    let mut tau = vec![0.0; mb.nv()];
    let jv = mb.joint_velocity_offset();
    mb.passive_torques(&pos, &vel, &mut tau[jv..jv + nj]);
    let f_ext = vec![Vector6::zeros(); mb.body_count()];
    let m = mb.mass_matrix(&pos)?;
    let acc = mb.accelerations(&pos, &vel, &tau, &f_ext)?;
    let rows: Vec<Vec<f64>> = (0..mb.nv())
        .map(|i| (0..mb.nv()).map(|k| m[(i, k)]).collect())
        .collect();
    Ok(json!({ "pos": pos, "vel": vel, "mass_matrix": rows, "acc": acc.as_slice() }))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let states: usize = args.get(2).map_or(Ok(8), |s| s.parse())?;
    let mut models: Vec<(String, String, Multibody)> = Vec::new();
    for concept in LegConcept::ALL {
        let hex = Hexapod::preset(concept)?;
        models.push((
            format!("hexapod concept {}", concept.number()),
            hex.to_mjcf(TIMESTEP)?,
            hex.multibody().clone(),
        ));
    }
    for (name, floating) in [
        ("oblique tree, floating base", true),
        ("oblique tree, fixed base", false),
    ] {
        let mb = oblique_tree(floating)?;
        models.push((name.into(), mb.to_mjcf(name, TIMESTEP)?, mb));
    }
    let mut rng = Rng::new(0x6d75_6a6f_636f);
    let mut out = Vec::new();
    for (name, mjcf, mb) in &models {
        let s: Result<Vec<Value>, _> = (0..states).map(|_| state_json(mb, &mut rng)).collect();
        out.push(json!({
            "name": name,
            "mjcf": mjcf,
            "floating": mb.is_floating(),
            "nv": mb.nv(),
            "joints": (1..=mb.bodies().len()).map(mjcf_joint_name).collect::<Vec<_>>(),
            "states": s?,
        }));
    }
    let doc = json!({
        "generator": "hexapod-cpg example mujoco_export",
        "conventions": "base position [p_WB, q_WB (w, x, y, z)]; base velocity (omega_B; v_B) in base coordinates; acc = d(vel)/dt under the joint springs and dampers only",
        "models": out,
    });
    let text = serde_json::to_string(&doc)?;
    match args.get(1) {
        Some(path) => {
            let tmp = format!("{path}.tmp");
            {
                let mut f = std::fs::File::create(&tmp)?;
                f.write_all(text.as_bytes())?;
                f.sync_all()?;
            }
            std::fs::rename(&tmp, path)?;
            eprintln!("wrote {} models × {states} states to {path}", models.len());
        }
        None => println!("{text}"),
    }
    Ok(())
}
