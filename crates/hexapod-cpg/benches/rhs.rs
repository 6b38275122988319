//! Cost of one right-hand side of each leg concept at a state of a running tripod gait (0.3 s
//! after the start, three feet in stance), and of its parts: the kinematics pass and the
//! articulated-body forward dynamics. Short measurement for 2 cores.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod_cpg::{Hexapod, LegConcept};
use phs_core::ode::{Method, NoEvents, OdeSystem, SolverOptions, solve};
use std::hint::black_box;

fn running_state(hex: &Hexapod) -> Vec<f64> {
    let x0 = hex.initial_state(0.001).expect("initial state");
    let so = SolverOptions::new(1e-6, 1e-8).expect("tolerances");
    let sol = solve(Method::Dopri5, hex, 0.0, &x0, 0.3, &NoEvents, &so).expect("run");
    sol.last_state().to_vec()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("hexapod_rhs");
    g.sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for concept in LegConcept::ALL {
        let hex = Hexapod::preset(concept).expect("valid hexapod");
        let x = running_state(&hex);
        let mut dx = vec![0.0; x.len()];
        let mut ws = OdeSystem::workspace(&hex);
        let n = concept.number();
        g.bench_function(format!("concept_{n}_rhs"), |b| {
            b.iter(|| hex.rhs(0.3, black_box(&x), &mut dx, &mut ws).expect("rhs"))
        });
        let mb = hex.multibody();
        let (pos, vel) = hex.multibody_state(&x).expect("state");
        let mut kin = mb.kinematics(pos, vel);
        g.bench_function(format!("concept_{n}_kinematics"), |b| {
            b.iter(|| mb.kinematics_into(black_box(pos), vel, &mut kin))
        });
        let tau = vec![0.0; mb.nv()];
        let mut acc = vec![0.0; mb.nv()];
        let mut mws = mb.workspace();
        g.bench_function(format!("concept_{n}_accelerations_with"), |b| {
            b.iter(|| {
                mb.accelerations_with(&mut mws, black_box(pos), vel, &tau, &[], &mut acc)
                    .expect("aba")
            })
        });
        let mut m = nalgebra::DMatrix::zeros(mb.nv(), mb.nv());
        g.bench_function(format!("concept_{n}_mass_matrix_with"), |b| {
            b.iter(|| {
                mb.mass_matrix_with(&mut mws, black_box(pos), &mut m)
                    .expect("crba")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
