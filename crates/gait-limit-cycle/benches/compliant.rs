//! Hot paths of the compliant-contact walker (report §2.2): one stride from the γ = 0.009
//! fixed point at the report's tolerance 1e-10 with the stiff (Radau5) and the explicit
//! (Dopri5) integrator, one stride with the variational equations (sensitivities), and one
//! basin cell (a perturbed start walked until it converges).
//! Short measurement times for 2 cores.

use criterion::{Criterion, criterion_group, criterion_main};
use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantParams, CompliantWalker, SectionCoords,
};
use gait_limit_cycle::{BasinCriterion, trial};
use phs_core::ode::Method;
use std::hint::black_box;
use std::time::Duration;

fn setup() -> (CompliantWalker, Vec<f64>) {
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).expect("valid"));
    // the default gait: rigid seed, 10 strides, Newton to 1e-9 at Radau5 1e-12
    let c = w.gait_at(gamma).expect("cycle").cycle;
    (w, c.fixed_point.z)
}

fn stride(c: &mut Criterion) {
    let (w, z) = setup();
    let start = SectionCoords { walker: &w }.lift(&z);
    for (name, integ) in [
        ("compliant_stride_radau5_1e-10", Method::Radau5),
        ("compliant_stride_dopri5_1e-10", Method::Dopri5),
    ] {
        let opts = CompliantOptions::new(1e-10, 1e-10, integ).expect("valid");
        c.bench_function(name, |b| {
            b.iter(|| w.stride(black_box(&start), &opts).expect("stride"))
        });
    }
    // the stride with the variational equations (one stride-map Jacobian, 8 × 8)
    let opts = CompliantOptions::new(1e-10, 1e-10, Method::Radau5).expect("valid");
    c.bench_function("compliant_stride_sensitivity_radau5_1e-10", |b| {
        b.iter(|| {
            w.stride_with_sensitivity(black_box(&start), &opts)
                .expect("stride")
        })
    });
}

fn basin_cell(c: &mut Criterion) {
    let (w, z) = setup();
    let coords = SectionCoords { walker: &w };
    let mut p = z.clone();
    p[1] *= 1.02;
    let start = coords.lift(&p);
    let opts = CompliantOptions::new(1e-10, 1e-10, Method::Radau5).expect("valid");
    let centers = vec![z];
    let map = CompliantMap::full(&w, opts);
    let criterion = BasinCriterion::first_entry(50, 1e-6);
    c.bench_function("compliant_basin_cell", |b| {
        b.iter(|| trial(&map, black_box(&start), 0.0, &centers, &criterion).expect("cell"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = stride, basin_cell
}
criterion_main!(benches);
