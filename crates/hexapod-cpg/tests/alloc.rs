//! No heap allocation in the hot loop: the right-hand sides of the hexapod (every concept,
//! both oscillator models), of a bare [`Multibody`], the articulated-body algorithm and the
//! joint-space `*_with` methods (mass matrix, inverse dynamics, accelerations, Jacobian) run
//! in caller-owned workspaces, grown once by a warm-up evaluation; a run with the fixed-step
//! Rosenbrock-W integrator allocates per recorded sample, not per step. Counted with dhat's global allocator in testing mode (a
//! hand-written counting allocator needs `unsafe`, which the workspace forbids); dhat allows
//! one profiler at a time, hence one check in this file. The file runs without the libtest
//! harness (`harness = false` in Cargo.toml): dhat counts the allocations of every thread, and
//! libtest's main thread allocates its bookkeeping (timeout queue, channel wakers) while the
//! test thread runs, which made the count racy.

use hexapod_cpg::{
    Base, Body, CpgCommand, CpgParams, Expressed, Gait, Hexapod, HexapodParams, HipMap, Integrator,
    JointKind, JointSpring, LegConcept, Multibody, OscillatorModel, RigidInertia, RunOptions,
};
use nalgebra::{DMatrix, Isometry3, Matrix3, Matrix6xX, Point3, Unit, Vector3, Vector6};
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
    let mut mass = DMatrix::zeros(nv, nv);
    let mut jac = Matrix6xX::zeros(nv);
    let mut tau_out = vec![0.0; nv];
    let tau_gen = vec![0.05; nv];
    let joint_space = |wsm: &mut hexapod_cpg::DynamicsWorkspace,
                       mass: &mut DMatrix<f64>,
                       jac: &mut Matrix6xX<f64>,
                       tau_out: &mut [f64],
                       acc: &mut [f64],
                       xm: &[f64]| {
        let (pos, vel) = xm.split_at(nq);
        mb.mass_matrix_with(wsm, pos, mass).unwrap();
        mb.inverse_dynamics_with(wsm, pos, vel, &tau_gen, &f_ext, tau_out)
            .unwrap();
        mb.accelerations_with(wsm, pos, vel, &tau_gen, &f_ext, acc)
            .unwrap();
        mb.jacobian_with(
            wsm,
            pos,
            n,
            &Point3::new(0.0, 0.0, -0.1),
            Expressed::Body,
            jac,
        )
        .unwrap();
        mass.sum() + tau_out.iter().sum::<f64>() + acc.iter().sum::<f64>() + jac.sum()
    };
    joint_space(&mut wsm, &mut mass, &mut jac, &mut tau_out, &mut acc, &xm);
    let ros2 = |step: f64| RunOptions {
        duration: 0.2,
        settle: 0.1,
        integrator: Integrator::LinearlyImplicit { step },
        ..RunOptions::default()
    };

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
        checksum += joint_space(&mut wsm, &mut mass, &mut jac, &mut tau_out, &mut acc, &xm);
    }
    let counted = dhat::HeapStats::get();
    assert!(checksum.is_finite());
    let allocations = counted.total_blocks - before.total_blocks;
    assert_eq!(
        allocations, 0,
        "{allocations} heap allocations in {EVALUATIONS} rounds of right-hand sides"
    );
    // the same 40 samples with 200 and with 800 steps: the steps must not allocate (a
    // per-step allocation would add ≥ 600 blocks; the samples' own allocations differ only
    // by whether a sample has feet in contact)
    let hex = &systems[0].0;
    let coarse = hex.run(&ros2(1e-3)).unwrap();
    let mid = dhat::HeapStats::get();
    let fine = hex.run(&ros2(2.5e-4)).unwrap();
    let after = dhat::HeapStats::get();
    assert_eq!((coarse.stats.steps, fine.stats.steps), (200, 800));
    let (n_coarse, n_fine) = (
        mid.total_blocks - counted.total_blocks,
        after.total_blocks - mid.total_blocks,
    );
    assert!(
        n_fine.abs_diff(n_coarse) <= 2 * coarse.samples.len() as u64,
        "a ROS2 run allocated {n_coarse} blocks with 200 steps, {n_fine} with 800"
    );
    // the counter does count: one boxed value is one block
    let boxed = std::hint::black_box(Box::new(checksum));
    let control = dhat::HeapStats::get();
    assert_eq!(control.total_blocks - after.total_blocks, 1);
    drop(boxed);
}
