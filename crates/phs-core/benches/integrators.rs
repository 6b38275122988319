//! Integrator benchmarks: one step and a full solve of the Van der Pol oscillator, non-stiff
//! (μ = 1, t ∈ [0, 20] s) and stiff (μ = 1000, the Test Set's t ∈ [0, 2000] s), DOPRI5 and
//! Radau5 side by side at rtol = atol = 1e-6 (the shared `test_models::VanDerPol`, analytic
//! Jacobian); plus one discrete-gradient step of a pendulum.
//! Sized for 2 cores: 10 samples, short warm-up and measurement times.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use phs_core::ode::test_models::VanDerPol;
use phs_core::ode::{
    DiscreteGradient, DiscreteGradientOptions, Dopri5, Method, NoEvents, Radau5, Record,
    SolverOptions, Stepper, solve,
};
use phs_core::{Dissipation, PortHamiltonian, SkewSymmetric};

/// Pendulum H = p²/2 + (1 − cos q), lossless.
struct Pendulum;
impl PortHamiltonian for Pendulum {
    fn state_dim(&self) -> usize {
        2
    }
    fn input_dim(&self) -> usize {
        0
    }
    fn hamiltonian(&self, x: &DVector<f64>) -> f64 {
        0.5 * x[1] * x[1] + 1.0 - x[0].cos()
    }
    fn gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_vec(vec![x[0].sin(), x[1]])
    }
    fn structure(&self, _x: &DVector<f64>) -> SkewSymmetric {
        SkewSymmetric::new_unchecked(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]))
    }
    fn dissipation(&self, _x: &DVector<f64>) -> Dissipation {
        Dissipation::zeros(2)
    }
    fn input_map(&self, _x: &DVector<f64>) -> DMatrix<f64> {
        DMatrix::zeros(2, 0)
    }
}

fn options() -> SolverOptions {
    SolverOptions::new(1e-6, 1e-6)
        .unwrap()
        .with_max_steps(10_000_000)
        .unwrap()
        .with_record(Record::Nothing)
}

fn bench_steps(c: &mut Criterion) {
    let opts = options();
    let mut g = c.benchmark_group("one_step");
    for mu in [1.0, 1000.0] {
        let sys = VanDerPol { mu };
        g.bench_function(format!("dopri5_vdp_mu{mu}"), |b| {
            b.iter_batched(
                || Dopri5::new(&sys, NoEvents, 0.0, &[2.0, 0.0], 2000.0, &opts).unwrap(),
                |mut s| black_box(s.step().unwrap()),
                BatchSize::SmallInput,
            )
        });
        g.bench_function(format!("radau5_vdp_mu{mu}"), |b| {
            b.iter_batched(
                || Radau5::new(&sys, NoEvents, 0.0, &[2.0, 0.0], 2000.0, &opts).unwrap(),
                |mut s| black_box(s.step().unwrap()),
                BatchSize::SmallInput,
            )
        });
    }
    let x0 = DVector::from_vec(vec![2.0, 0.0]);
    let dg_opts = DiscreteGradientOptions::new(0.1).unwrap();
    let u = DVector::zeros(0);
    g.bench_function("discrete_gradient_pendulum", |b| {
        b.iter_batched(
            || DiscreteGradient::new(Pendulum, 0.0, &x0, dg_opts).unwrap(),
            |mut s| black_box(s.step(&u).unwrap()),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

fn bench_solves(c: &mut Criterion) {
    let opts = options();
    let mut g = c.benchmark_group("full_solve");
    for (mu, t_end) in [(1.0, 20.0), (1000.0, 2000.0)] {
        let sys = VanDerPol { mu };
        for method in [Method::Dopri5, Method::Radau5] {
            g.bench_function(format!("{method:?}_vdp_mu{mu}").to_lowercase(), |b| {
                b.iter(|| {
                    black_box(
                        solve(method, &sys, 0.0, &[2.0, 0.0], t_end, &NoEvents, &opts).unwrap(),
                    )
                })
            });
        }
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_steps, bench_solves
}
criterion_main!(benches);
