//! Export multibody trees and seeded random states with our joint-space dynamics as JSON, for
//! the independent check against Pinocchio in `bench/peers/pinocchio/` (`compare.py` builds
//! the same trees in Pinocchio and compares).
//!
//! ```text
//! cargo run --release -p hexapod-cpg --example pinocchio_export -- [out.json] [states per model]
//! ```
//!
//! Without a path the JSON goes to standard output. Models: the hexapod's multibody for the
//! three leg concepts (floating base, 43–61 bodies) and a tree with rotated joint frames and
//! oblique axes on a floating and on a fixed base. Per state: position, velocity, joint-space
//! forces `tau` and external body wrenches `f_ext`, with our mass matrix (CRBA), the
//! articulated-body accelerations under `(tau, f_ext)`, the inverse dynamics (RNEA) of a
//! random acceleration `acc_in` under `f_ext`, the gravity forces, the kinetic and potential
//! energies and the world-expressed Jacobian of a point of the last body.
//!
//! Conventions of the file (ours; `compare.py` converts): 6-vectors angular first; base
//! position `[p_WB, q_WB as (w, x, y, z)]`, base velocity the body twist `(ω_B; v_B)` in base
//! coordinates; wrenches in body coordinates about the body origin; body frame = joint frame
//! after the joint motion, placement `X_PJ` = translation and quaternion `(w, x, y, z)`.

use std::io::Write;

use hexapod_cpg::{
    Base, Body, Expressed, Hexapod, JointKind, JointSpring, LegConcept, Multibody, RigidInertia,
};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};
use serde_json::{Value, json};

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
            spring: JointSpring::default(),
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

fn inertia_json(r: &RigidInertia) -> Value {
    let i = &r.inertia_com;
    json!({
        "mass": r.mass,
        "com": r.com.as_slice(),
        "inertia_com": (0..3).map(|k| vec![i[(k, 0)], i[(k, 1)], i[(k, 2)]]).collect::<Vec<_>>(),
    })
}

fn model_json(name: &str, mb: &Multibody) -> Result<Value, hexapod_cpg::Error> {
    let base = match mb.base() {
        Base::Fixed => Value::Null,
        Base::Floating(r) => inertia_json(r),
    };
    let bodies: Vec<Value> = mb
        .bodies()
        .iter()
        .map(|b| {
            let t = b.placement.translation.vector;
            let q = b.placement.rotation;
            json!({
                "parent": b.parent,
                "kind": match b.kind { JointKind::Revolute => "revolute", JointKind::Prismatic => "prismatic" },
                "axis": b.axis.as_slice(),
                "placement": { "translation": t.as_slice(), "quaternion_wxyz": [q.w, q.i, q.j, q.k] },
                "inertia": inertia_json(&b.inertia),
            })
        })
        .collect();
    Ok(json!({
        "name": name,
        "floating": mb.is_floating(),
        "gravity": mb.gravity().as_slice(),
        "base": base,
        "bodies": bodies,
    }))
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
    let tau = rng.symmetric_vec(mb.nv(), 1.0);
    let acc_in = rng.symmetric_vec(mb.nv(), 5.0);
    let mut f_ext: Vec<Vector6<f64>> = (0..mb.body_count())
        .map(|_| Vector6::from_column_slice(&rng.symmetric_vec(6, 1.0)))
        .collect();
    if !mb.is_floating() {
        f_ext[0] = Vector6::zeros(); // body 0 is the world
    }
    let m = mb.mass_matrix(&pos)?;
    let acc = mb.accelerations(&pos, &vel, &tau, &f_ext)?;
    let tau_rnea = mb.inverse_dynamics(&pos, &vel, &acc_in, &f_ext)?;
    let gravity = mb.gravity_forces(&pos)?;
    let energy = mb.energy(&pos, &vel)?;
    let last = mb.body_count() - 1;
    let point = Point3::new(0.02, -0.01, -0.03);
    let j = mb.jacobian(&pos, last, &point, Expressed::World)?;
    let rows = |r: usize, c: usize, f: &dyn Fn(usize, usize) -> f64| -> Vec<Vec<f64>> {
        (0..r).map(|i| (0..c).map(|k| f(i, k)).collect()).collect()
    };
    Ok(json!({
        "pos": pos,
        "vel": vel,
        "tau": tau,
        "f_ext": f_ext.iter().map(|f| f.as_slice().to_vec()).collect::<Vec<_>>(),
        "acc_in": acc_in,
        "mass_matrix": rows(mb.nv(), mb.nv(), &|i, k| m[(i, k)]),
        "acc_aba": acc.as_slice(),
        "tau_rnea": tau_rnea.as_slice(),
        "gravity_forces": gravity.as_slice(),
        "kinetic_energy": energy.kinetic,
        "potential_energy": energy.gravitational,
        "jacobian_body": last,
        "jacobian_point": point.coords.as_slice(),
        "jacobian_world": rows(6, mb.nv(), &|i, k| j[(i, k)]),
    }))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let states: usize = args.get(2).map_or(Ok(8), |s| s.parse())?;
    let mut models: Vec<(String, Multibody)> = Vec::new();
    for concept in LegConcept::ALL {
        let hex = Hexapod::preset(concept)?;
        models.push((
            format!("hexapod concept {}", concept.number()),
            hex.multibody().clone(),
        ));
    }
    models.push(("oblique tree, floating base".into(), oblique_tree(true)?));
    models.push(("oblique tree, fixed base".into(), oblique_tree(false)?));
    let mut rng = Rng::new(0x5eed_f00d);
    let mut out = Vec::new();
    for (name, mb) in &models {
        let mut m = model_json(name, mb)?;
        let s: Result<Vec<Value>, _> = (0..states).map(|_| state_json(mb, &mut rng)).collect();
        m["states"] = Value::Array(s?);
        out.push(m);
    }
    let doc = json!({
        "generator": "hexapod-cpg example pinocchio_export",
        "conventions": "angular-first 6-vectors; base position [p_WB, q_WB (w, x, y, z)]; base velocity (omega_B; v_B) in base coordinates; wrenches (m; f) in body coordinates about the body origin; jacobian_world: V_WBp_W = J v, (omega; v) in world axes",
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
