//! Write, for each leg concept, what a MuJoCo model of the walking robot needs
//! (`bench/peers/mujoco/walk.py`): the MJCF of the tree, the joint names, the initial state of
//! `Hexapod::run`, the feet (body name, point), the hip joints, the servo and contact
//! parameters, and the hip targets `(q_d, q̇_d)` of the open-loop CPG on a 0.25 ms grid
//! (the CPG does not depend on the mechanics, so the targets are a function of time).
//!
//! ```text
//! cargo run --release -p hexapod-cpg --example mujoco_walk_export -- [out.json [seconds]]
//! ```
//!
//! Without a path the JSON goes to standard output.

use hexapod_cpg::{Hexapod, LEG_COUNT, Leg, LegConcept, mjcf_body_name, mjcf_joint_name};
use phs_core::ode::{Method, NoEvents, Record, SolverOptions, solve};
use serde_json::{Value, json};

/// Grid of the recorded hip targets (s).
const TARGET_DT: f64 = 2.5e-4;

fn model(concept: LegConcept, duration: f64) -> Result<Value, Box<dyn std::error::Error>> {
    let hex = Hexapod::preset(concept)?;
    let x0 = hex.initial_state(0.001)?;
    let range = hex.cpg_state_range();
    let n = (duration / TARGET_DT).round() as usize;
    let times: Vec<f64> = (1..=n).map(|k| k as f64 * TARGET_DT).collect();
    let so = SolverOptions::new(1e-10, 1e-12)?
        .with_max_steps(10_000_000)?
        .with_record(Record::Times(times.clone()));
    let sol = solve(
        Method::Dopri5,
        hex.cpg(),
        0.0,
        &x0[range.clone()],
        duration,
        &NoEvents,
        &so,
    )?;
    let mut targets = Vec::with_capacity(n + 1);
    let mut x = x0.clone();
    let mut push = |t: f64, c: &[f64], x: &mut Vec<f64>| {
        x[range.clone()].copy_from_slice(c);
        let tg = hex.hip_targets(t, x);
        let row: Vec<f64> = tg
            .iter()
            .flat_map(|g| [g.lift, g.fore_aft, g.lift_rate, g.fore_aft_rate])
            .collect();
        targets.push(row);
    };
    push(0.0, &x0[range.clone()], &mut x);
    for (t, c) in sol.iter() {
        push(t, c, &mut x);
    }
    let mb = hex.multibody();
    let (pos, vel) = hex.multibody_state(&x0)?;
    let feet: Vec<Value> = Leg::ALL
        .iter()
        .map(|&leg| {
            let (b, p) = hex.foot(leg);
            json!({"body": mjcf_body_name(b), "point": [p.x, p.y, p.z]})
        })
        .collect();
    let hips: Vec<Value> = Leg::ALL
        .iter()
        .map(|&leg| {
            let (l, f) = hex.hip_joints(leg);
            json!({"lift": mjcf_joint_name(l), "fore_aft": mjcf_joint_name(f)})
        })
        .collect();
    let p = hex.params();
    assert_eq!(feet.len(), LEG_COUNT);
    Ok(json!({
        "name": format!("hexapod concept {}", concept.number()),
        "mjcf": hex.to_mjcf(1e-3)?,
        "joints": (1..=mb.joint_count()).map(mjcf_joint_name).collect::<Vec<_>>(),
        "pos": pos,
        "vel": vel,
        "feet": feet,
        "hips": hips,
        "servo": {"kp": p.servo.kp, "kd": p.servo.kd, "limit": p.servo.torque_limit},
        "contact": {"stiffness": p.contact.stiffness, "damping": p.contact.damping,
                    "friction": p.contact.friction},
        "frequency": hex.cpg().command().frequency_hz,
        "target_dt": TARGET_DT,
        "targets": targets,
    }))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let duration: f64 = args.get(2).map_or(Ok(1.2), |s| s.parse())?;
    let models = LegConcept::ALL
        .iter()
        .map(|&c| model(c, duration))
        .collect::<Result<Vec<_>, _>>()?;
    let text = serde_json::to_string(&json!({"models": models}))?;
    match args.get(1) {
        // written beside the target and renamed: a killed run leaves the old file or the new
        Some(path) => {
            let tmp = format!("{path}.tmp");
            std::fs::write(&tmp, text)?;
            std::fs::rename(&tmp, path)?;
            eprintln!("wrote {} models to {path}", models.len());
        }
        None => println!("{text}"),
    }
    Ok(())
}
