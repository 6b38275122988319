//! No heap allocation in the hot loop: the right-hand sides of the hexapod (every concept,
//! both oscillator models), of a bare [`Multibody`] and the articulated-body algorithm run in
//! caller-owned workspaces, grown once by a warm-up evaluation. Counted with dhat's global allocator in testing mode (a
//! hand-written counting allocator needs `unsafe`, which the workspace forbids); dhat allows
//! one profiler at a time, hence one check in this file. The file runs without the libtest
//! harness (`harness = false` in Cargo.toml): dhat counts the allocations of every thread, and
//! libtest's main thread allocates its bookkeeping (timeout queue, channel wakers) while the
//! test thread runs, which made the count racy.

use hexapod_cpg::{
    Base, Body, CpgCommand, CpgParams, Gait, Hexapod, HexapodParams, HipMap, JointKind,
    JointSpring, LegConcept, Multibody, OscillatorModel, RigidInertia,
};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3, Vector6};
use phs_core::ode::OdeSystem;

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Right-hand-side evaluations counted per system.
const EVALUATIONS: usize = 200;

fn pendulum_chain() -> Multibody {
    let link = RigidInertia::new(
        0.5,
        Vector3::new(0.0, 0.0, -0.1),
        Matrix3::from_diagonal(&Vector3::new(2e-3, 2e-3, 1e-4)),
    )
    .unwrap();
    let body = |parent: usize, kind: JointKind, axis: Vector3<f64>| Body {
        parent,
        kind,
        axis: Unit::new_normalize(axis),
        placement: Isometry3::translation(0.0, 0.0, if parent == 0 { 0.0 } else { -0.2 }),
        inertia: link,
        spring: JointSpring::new(3.0, 0.1, 0.0).unwrap(),
    };
    Multibody::new(
        Base::Floating(
            RigidInertia::cuboid(1.0, Vector3::new(0.2, 0.1, 0.05), Vector3::zeros()).unwrap(),
        ),
        vec![
            body(0, JointKind::Revolute, Vector3::y()),
            body(1, JointKind::Prismatic, Vector3::z()),
            body(2, JointKind::Revolute, Vector3::x()),
        ],
        Vector3::new(0.0, 0.0, -hexapod_cpg::STANDARD_GRAVITY),
    )
    .unwrap()
}

fn main() {
    hot_loop_does_not_allocate();
    println!("alloc: the hot loop did not allocate");
}

fn hot_loop_does_not_allocate() {
    // build every model and buffer before counting
    let mut systems: Vec<(Hexapod, Vec<f64>, Vec<f64>)> = Vec::new();
    for concept in LegConcept::ALL {
        for model in [
            OscillatorModel::Phase,
            OscillatorModel::Hopf,
            OscillatorModel::Matsuoka,
        ] {
            let hex = Hexapod::new(
                HexapodParams::new(concept),
                model,
                CpgParams::default(),
                CpgCommand::new(5.0, 0.35, Gait::Tripod).unwrap(),
                HipMap::hexapod_default(),
            )
            .unwrap();
            // 5 mm below the ground: the feet carry contact forces
            let x = hex.initial_state(-0.005).unwrap();
            let dx = vec![0.0; hex.dim()];
            systems.push((hex, x, dx));
        }
    }
    let mb = pendulum_chain();
    let mut xm: Vec<f64> = mb.position(&Isometry3::translation(0.0, 0.0, 1.0), &[0.3, 0.01, -0.2]);
    xm.extend_from_slice(&[0.1, -0.2, 0.3, 0.0, 0.1, 0.0, 1.0, -0.5, 0.2]);
    let mut dxm = vec![0.0; mb.dim()];
    let (nq, nv, n) = (mb.nq(), mb.nv(), mb.joint_count());
    let kin = mb.kinematics(&xm[..nq], &xm[nq..]);
    let tau = vec![0.1; n];
    let f_ext = vec![Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 2.0); n + 1];
    let mut acc = vec![0.0; nv];
    // one caller-owned workspace per model, grown by a warm-up evaluation
    let mut workspaces: Vec<_> = systems.iter().map(|(hex, _, _)| hex.workspace()).collect();
    for ((hex, x, dx), ws) in systems.iter_mut().zip(&mut workspaces) {
        hex.rhs(0.0, x, dx, ws).unwrap();
    }
    let mut wsm = mb.workspace();
    mb.rhs(0.0, &xm, &mut dxm, &mut wsm).unwrap();

    let _profiler = dhat::Profiler::builder().testing().build();
    let before = dhat::HeapStats::get();
    let mut checksum = 0.0;
    for k in 0..EVALUATIONS {
        let t = 1e-3 * k as f64;
        for ((hex, x, dx), ws) in systems.iter_mut().zip(&mut workspaces) {
            hex.rhs(t, x, dx, ws).unwrap();
            let _ = hex.hip_targets(t, x);
            checksum += dx.iter().sum::<f64>();
            // move along the flow so that the evaluations see different states
            for (xi, di) in x.iter_mut().zip(dx.iter()) {
                *xi += 1e-6 * di;
            }
        }
        mb.rhs(t, &xm, &mut dxm, &mut wsm).unwrap();
        mb.forward_dynamics_with(&mut wsm, &kin, &xm[..nq], &xm[nq..], &tau, &f_ext, &mut acc);
        checksum += dxm.iter().sum::<f64>() + acc.iter().sum::<f64>();
    }
    let after = dhat::HeapStats::get();
    assert!(checksum.is_finite());
    let allocations = after.total_blocks - before.total_blocks;
    assert_eq!(
        allocations, 0,
        "{allocations} heap allocations in {EVALUATIONS} rounds of right-hand sides"
    );
    // the counter does count: one boxed value is one block
    let boxed = std::hint::black_box(Box::new(checksum));
    let control = dhat::HeapStats::get();
    assert_eq!(control.total_blocks - after.total_blocks, 1);
    drop(boxed);
}
