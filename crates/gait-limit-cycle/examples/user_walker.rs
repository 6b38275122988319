//! A walker written from scratch gets the crate's analyses by implementing its traits: a
//! rimless wheel (McGeer 1990; Coleman, Chatterjee & Ruina 1997) on a slope.
//!
//! The model, in units with g/l = 1: spokes of length 1 at half-angle α between neighbours,
//! point mass at the hub, stance spoke at angle θ from the vertical (positive downhill),
//!
//! ```text
//! θ̈ = sin θ                                     (inverted pendulum about the stance tip)
//! g(x) = cos θ − cos(2α − θ) + tan γ (sin θ + sin(2α − θ)) + d     (leading tip reaches the ground,
//!                                                                  d: step-down height)
//! θ⁺ = θ⁻ − 2α,  θ̇⁺ = cos(2α) θ̇⁻                (plastic impact, angular momentum about the new tip)
//! ```
//!
//! On level slope ground the heel strike happens at θ = α + γ. By energy conservation over
//! the stance, `θ̇₁ = cos 2α · (θ̇₀² + 4 sin α sin γ)^{1/2}`, so the gait has the fixed point
//! `θ̇*² = 4 sin α sin γ cos² 2α / (1 − cos² 2α)` and the multiplier `cos² 2α` (the second
//! multiplier, of θ, is 0: every stride starts at θ = γ − α). The example checks both.
//!
//! Implementing [`Autonomous`], [`HybridSystem`] and [`SectionChart`] gives the stride map
//! ([`StrideMap`]) and with it fixed points and multipliers ([`find_fixed_point`]), period
//! detection ([`detect_period`]) and basins ([`basin_of_attraction`]); [`StepDown`] makes the
//! stride map a [`gait_limit_cycle::Walker`], with the walker analyses shared with the compliant
//! walker: step-down robustness ([`step_down_robustness`]), trials, walks, settling.
//! Run with `cargo run -p gait-limit-cycle --example user_walker`.

use gait_limit_cycle::nalgebra::DMatrix;
use gait_limit_cycle::{
    Autonomous, BasinCriterion, BasinGrid, ConvergenceRule, Direction, FixedPointOptions,
    GuardAction, HybridSystem, PeriodOptions, Periodicity, ScanOptions, SectionChart,
    SectionCoordinate, StepDown, StrideMap, StrideOptions, basin_of_attraction, detect_period,
    find_fixed_point, step_down_robustness,
};

/// A rimless wheel: spoke half-angle `alpha`, slope `gamma` (rad), and the height `drop` by
/// which the ground of the next heel strike is lowered (spoke lengths).
#[derive(Debug, Clone, Copy)]
struct RimlessWheel {
    alpha: f64,
    gamma: f64,
    drop: f64,
}

impl Autonomous for RimlessWheel {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = x[0].sin();
    }
    fn jacobian(&self, x: &[f64], jac: &mut DMatrix<f64>) {
        jac.copy_from_slice(&[0.0, x[0].cos(), 1.0, 0.0]);
    }
}

impl HybridSystem for RimlessWheel {
    fn guard_count(&self) -> usize {
        1
    }
    fn guard(&self, _i: usize, x: &[f64]) -> f64 {
        let (th, a) = (x[0], self.alpha);
        th.cos() - (2.0 * a - th).cos()
            + self.gamma.tan() * (th.sin() + (2.0 * a - th).sin())
            + self.drop
    }
    fn guard_direction(&self, _i: usize) -> Direction {
        Direction::Falling
    }
    fn on_guard(&self, _i: usize, _x: &[f64]) -> GuardAction {
        GuardAction::Reset
    }
    fn reset(&self, _i: usize, x: &[f64], out: &mut [f64]) {
        out[0] = x[0] - 2.0 * self.alpha;
        out[1] = (2.0 * self.alpha).cos() * x[1];
    }
}

/// The section just after a heel strike; its coordinates are the whole state `(θ, θ̇)`.
impl SectionChart for RimlessWheel {
    fn reduced_dim(&self) -> usize {
        2
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x.copy_from_slice(z);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z.copy_from_slice(x);
    }
    fn coordinates(&self) -> Vec<SectionCoordinate> {
        vec![
            SectionCoordinate::new("θ", "rad"),
            SectionCoordinate::new("θ̇", "√(g/l)"),
        ]
    }
}

impl StepDown for RimlessWheel {
    type Dropped = Self;
    fn with_ground_drop(&self, drop: f64) -> gait_limit_cycle::Result<Self> {
        Ok(Self { drop, ..*self })
    }
}

fn main() -> gait_limit_cycle::Result<()> {
    let wheel = RimlessWheel {
        alpha: std::f64::consts::PI / 8.0,
        gamma: 0.08,
        drop: 0.0,
    };
    let (a, g) = (wheel.alpha, wheel.gamma);
    let c2 = (2.0 * a).cos().powi(2);
    let rate = (4.0 * a.sin() * g.sin() * c2 / (1.0 - c2)).sqrt();

    // fixed point and multipliers (Jacobian by the variational equations and saltation)
    let map = StrideMap::new(wheel, StrideOptions::default());
    let fp = find_fixed_point(&map, &[g - a, 0.4], &FixedPointOptions::default())?;
    println!(
        "fixed point θ* = {:.9} rad, θ̇* = {:.9} (closed form {rate:.9}), stride time {:.4}",
        fp.z[0], fp.z[1], fp.duration
    );
    for m in &fp.modes.modes {
        println!(
            "  multiplier {:+.6} (closed form: cos² 2α = {c2:.6} and 0), mode weights θ {:.3}, θ̇ {:.3}",
            m.multiplier.re,
            m.weights()[0],
            m.weights()[1]
        );
    }
    // the integrator runs at rtol = atol = 1e-11: the closed forms hold to ≈ 1e-9
    assert!((fp.z[0] - (g - a)).abs() < 1e-9, "θ* = γ − α");
    assert!((fp.z[1] - rate).abs() < 1e-8, "θ̇* against the closed form");
    assert!((fp.eigenvalues[0].re - c2).abs() < 1e-6 && fp.eigenvalues[0].im == 0.0);
    assert!(fp.eigenvalues[1].norm() < 1e-6, "the θ multiplier is 0");

    // period detection: a perturbed start settles on the period-one gait
    match detect_period(&map, &[g - a, 0.5], &PeriodOptions::default())? {
        Periodicity::Period { p, .. } => println!("a start at θ̇ = 0.5 settles on period {p}"),
        Periodicity::Aperiodic { .. } => println!("a start at θ̇ = 0.5 has not settled"),
        Periodicity::Failed { steps, .. } => println!("a start at θ̇ = 0.5 fails after {steps}"),
    }

    // basin of attraction on an 11 × 11 grid around the fixed point (survive 50 strides)
    let grid = BasinGrid {
        axes: [0, 1],
        ranges: [[-0.05, 0.05], [-0.3, 0.3]],
        counts: [11, 11],
    };
    let basin = basin_of_attraction(&map, &fp.z, &grid, &BasinCriterion::default(), &|| ())?;
    let inside = basin.iter().filter(|c| c.inside).count();
    println!(
        "basin: {inside} of {} grid cells walk 50 strides",
        basin.len()
    );

    // step-down robustness: the largest drop of one heel strike the gait recovers from. A drop
    // adds energy, which the following impacts dissipate, so the wheel recovers from every
    // drop its leading spoke reaches before turning past the vertical (d < 1 − cos 2α −
    // tan γ sin 2α ≈ 0.236 here; the scan stops at 0.2)
    // (the dropped stride and 50 more, then within 1e-6 of the fixed point)
    let criterion = BasinCriterion {
        steps: 51,
        convergence_tol: Some(1e-6),
        rule: ConvergenceRule::AfterAllStrides,
    };
    let scan = ScanOptions {
        max: 0.2,
        scan: 10,
        tol: 1e-4,
    };
    let (h, mode) = step_down_robustness(&map, std::slice::from_ref(&fp.z), &scan, &criterion)?;
    let above = match mode {
        Some(m) => format!("above it the wheel ends in {m:?}"),
        None => "every scanned height is recovered from".to_string(),
    };
    println!("step-down robustness {h:.4} spoke lengths ({above})");
    assert!(
        h == 0.2 && mode.is_none(),
        "the wheel recovers from every reachable drop"
    );
    Ok(())
}
