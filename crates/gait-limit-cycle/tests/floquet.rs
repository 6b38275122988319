//! Floquet modes (faer eigenvectors of stride-map Jacobians): `A v = λ v` on seeded random
//! matrices and on the walkers' Jacobians, agreement with nalgebra's eigenvalues, analytic
//! cases with known eigenvectors, deterministic normalisation, invariance of a mode under the
//! stride map, and bad input as typed errors.

use gait_limit_cycle::compliant::{
    CompliantMap, CompliantOptions, CompliantParams, CompliantWalker,
};
use gait_limit_cycle::{
    CompassWalker, Error, FixedPointOptions, FloquetModes, MapOutcome, PoincareMap,
    SectionCoordinate, SimplestWalker, StrideMap, StrideOptions, find_fixed_point,
    sorted_eigenvalues,
};
use nalgebra::{Complex, DMatrix};
use proptest::prelude::*;

/// Backward error of a computed eigenpair of a well-scaled dense matrix: a small multiple of
/// n·ε (LAPACK's dgeev bound is O(n ε ‖A‖)); 100 ε covers n ≤ 8 with margin.
const RESIDUAL_TOL: f64 = 100.0 * f64::EPSILON;
/// faer's and nalgebra's eigenvalues of the same matrix, relative to ‖A‖_F: both are backward
/// stable, so they differ by the eigenvalue condition number times a few ε; random Gaussian
/// matrices of size ≤ 8 have condition numbers far below 1e4 except on a null set.
const EIG_AGREEMENT_TOL: f64 = 1e-10;
/// Analytic eigenvectors and eigenvalues of 2 × 2 and 3 × 3 cases: a few ulps of O(1) entries.
const ANALYTIC_TOL: f64 = 1e-14;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 200,
        failure_persistence: None,
        rng_seed: prop::test_runner::RngSeed::Fixed(0xf10_9e7),
        ..ProptestConfig::default()
    }
}

fn random_matrix() -> impl Strategy<Value = DMatrix<f64>> {
    (1usize..=8).prop_flat_map(|n| {
        prop::collection::vec(-1.0f64..1.0, n * n)
            .prop_map(move |v| DMatrix::from_row_slice(n, n, &v))
    })
}

/// `‖A v − λ v‖₂ / ‖A‖_F` recomputed independently of the crate.
fn residual(a: &DMatrix<f64>, lam: Complex<f64>, v: &[Complex<f64>]) -> f64 {
    let ac = a.map(|x| Complex::new(x, 0.0));
    let vc = nalgebra::DVector::from_column_slice(v);
    let r = &ac * &vc - vc.map(|c| c * lam);
    r.norm() / a.norm().max(f64::MIN_POSITIVE)
}

/// Every eigenvalue of `a` by faer is within `tol · ‖A‖_F` of a distinct nalgebra eigenvalue.
fn agrees_with_nalgebra(a: &DMatrix<f64>, modes: &FloquetModes, tol: f64) -> bool {
    let mut theirs = sorted_eigenvalues(a);
    let scale = a.norm().max(1.0);
    modes.modes.iter().all(|m| {
        let (k, d) = theirs
            .iter()
            .enumerate()
            .map(|(k, z)| (k, (z - m.multiplier).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .expect("same count");
        theirs.remove(k);
        d <= tol * scale
    })
}

/// The normalisation rule: unit norm, first component of largest modulus real and positive.
fn normalised(v: &[Complex<f64>]) -> bool {
    let norm = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    let max = v.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let p = v.iter().position(|c| c.norm() == max).expect("non-empty");
    (norm - 1.0).abs() <= 4.0 * f64::EPSILON && v[p].im == 0.0 && v[p].re > 0.0
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_matrices_eigenpairs(a in random_matrix()) {
        let modes = FloquetModes::of_matrix(&a).unwrap();
        prop_assert_eq!(modes.modes.len(), a.nrows());
        for m in &modes.modes {
            let r = residual(&a, m.multiplier, &m.vector);
            prop_assert!(r <= RESIDUAL_TOL, "residual {r:e} for λ = {}", m.multiplier);
            prop_assert!((m.residual - r).abs() <= RESIDUAL_TOL);
            prop_assert!(normalised(&m.vector));
            prop_assert_eq!(m.modulus, m.multiplier.norm());
            if m.is_real() {
                prop_assert!(m.vector.iter().all(|c| c.im == 0.0));
            }
        }
        // decreasing modulus, conjugate pairs adjacent with exactly conjugate vectors
        for w in modes.modes.windows(2) {
            prop_assert!(w[0].modulus >= w[1].modulus);
        }
        for (k, m) in modes.modes.iter().enumerate() {
            if m.multiplier.im > 0.0 {
                let c = &modes.modes[k + 1];
                prop_assert_eq!(c.multiplier, m.multiplier.conj());
                prop_assert!(m.vector.iter().zip(&c.vector).all(|(a, b)| *b == a.conj()));
            }
        }
        prop_assert!(agrees_with_nalgebra(&a, &modes, EIG_AGREEMENT_TOL));
        // bitwise reproducible
        prop_assert_eq!(FloquetModes::of_matrix(&a).unwrap(), modes);
    }
}

#[test]
fn scaled_rotation_has_circular_modes() {
    // A = ρ R(α): λ = ρ e^{±iα}, v = (1, ∓i)/√2 (A (1, −i) = (c + i s)(1, −i))
    let (rho, alpha) = (0.9_f64, 0.7_f64);
    let (s, c) = alpha.sin_cos();
    let a = DMatrix::from_row_slice(2, 2, &[rho * c, -rho * s, rho * s, rho * c]);
    let modes = FloquetModes::of_matrix(&a).unwrap();
    let lam = Complex::from_polar(rho, alpha);
    let m = &modes.modes[0];
    assert!(
        (m.multiplier - lam).norm() <= ANALYTIC_TOL,
        "{}",
        m.multiplier
    );
    assert_eq!(modes.modes[1].multiplier, m.multiplier.conj());
    // parallel to (1, −i)/√2: |⟨e, v⟩| = 1 and, after the normalisation, equal to it up to the
    // deterministic phase (pivot component real positive)
    let e = [
        Complex::new(1.0 / 2.0_f64.sqrt(), 0.0),
        Complex::new(0.0, -1.0 / 2.0_f64.sqrt()),
    ];
    let dot: Complex<f64> = e.iter().zip(&m.vector).map(|(a, b)| a.conj() * b).sum();
    assert!((dot.norm() - 1.0).abs() <= ANALYTIC_TOL, "{dot}");
    assert!(normalised(&m.vector));
    assert!((m.vector[0].norm() - m.vector[1].norm()).abs() <= ANALYTIC_TOL);
    assert!((m.modulus - rho).abs() <= ANALYTIC_TOL);
}

#[test]
fn shear_has_known_eigenvectors() {
    // upper triangular [[a, b], [0, d]]: λ = a with e₁, λ = d with (b, d − a)/‖·‖
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 0.0, -0.25]);
    let modes = FloquetModes::of_matrix(&a).unwrap();
    let (m0, m1) = (&modes.modes[0], &modes.modes[1]);
    assert_eq!(m0.multiplier, Complex::new(0.5, 0.0));
    assert_eq!(m1.multiplier, Complex::new(-0.25, 0.0));
    assert!((m0.vector[0] - Complex::new(1.0, 0.0)).norm() <= ANALYTIC_TOL);
    assert!(m0.vector[1].norm() <= ANALYTIC_TOL);
    // (1, −0.75)/1.25 = (0.8, −0.6), pivot (first, larger) component positive
    assert!((m1.vector[0] - Complex::new(0.8, 0.0)).norm() <= ANALYTIC_TOL);
    assert!((m1.vector[1] - Complex::new(-0.6, 0.0)).norm() <= ANALYTIC_TOL);
    assert_eq!(m1.dominant_coordinate(), 0);
    let w = m1.weights();
    assert!((w[0] - 0.64).abs() <= ANALYTIC_TOL && (w[1] - 0.36).abs() <= ANALYTIC_TOL);
    // in units of (1, 0.1) the second coordinate dominates: (0.8, −6)² / 36.64
    let ws = m1.weights_scaled(&[1.0, 0.1]).unwrap();
    assert!((ws[1] - 36.0 / 36.64).abs() <= ANALYTIC_TOL, "{ws:?}");
}

#[test]
fn diagonal_modes_are_sorted_unit_vectors() {
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.1, -0.9, 0.5]));
    let modes = FloquetModes::of_matrix(&a).unwrap();
    let got: Vec<f64> = modes.modes.iter().map(|m| m.multiplier.re).collect();
    assert_eq!(got, vec![-0.9, 0.5, 0.1]);
    for (m, axis) in modes.modes.iter().zip([1, 2, 0]) {
        assert_eq!(m.dominant_coordinate(), axis);
        assert!((m.vector[axis].re - 1.0).abs() <= ANALYTIC_TOL);
        assert_eq!(m.residual, 0.0);
    }
    assert_eq!(modes.slowest().unwrap().multiplier.re, -0.9);
}

#[test]
fn bad_input_is_a_typed_error() {
    let rect = DMatrix::<f64>::zeros(2, 3);
    assert!(matches!(
        FloquetModes::of_matrix(&rect),
        Err(Error::DimensionMismatch {
            expected: 2,
            got: 3,
            ..
        })
    ));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut a = DMatrix::<f64>::identity(3, 3);
        a[(1, 2)] = bad;
        assert!(matches!(
            FloquetModes::of_matrix(&a),
            Err(Error::NonFinite { .. })
        ));
    }
    let labels = vec![SectionCoordinate::new("θ", "rad")];
    assert!(matches!(
        FloquetModes::new(&DMatrix::identity(2, 2), labels),
        Err(Error::DimensionMismatch {
            expected: 2,
            got: 1,
            ..
        })
    ));
    let modes = FloquetModes::of_matrix(&DMatrix::identity(2, 2)).unwrap();
    assert!(matches!(
        modes.modes[0].weights_scaled(&[1.0]),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        modes.modes[0].weights_scaled(&[1.0, 0.0]),
        Err(Error::NonPositive { .. })
    ));
    // empty section: no modes, not an error
    let empty = FloquetModes::of_matrix(&DMatrix::<f64>::zeros(0, 0)).unwrap();
    assert!(empty.modes.is_empty() && empty.slowest().is_none());
    // the zero matrix: residual 0 (no division by ‖A‖ = 0)
    let zero = FloquetModes::of_matrix(&DMatrix::<f64>::zeros(3, 3)).unwrap();
    assert!(
        zero.modes
            .iter()
            .all(|m| m.residual == 0.0 && m.modulus == 0.0)
    );
}

/// A stride along a mode: with `δ = ε Re v`, `S(z* + δ) − z* = ε Re(λ v) + O(ε²)` (for a
/// complex pair `DS Re v = Re(λ v)`). The second-order remainder of the rigid walkers' maps was
/// measured below 10 ε², the integration error is ≈ 1e-11 (rigid) and ≈ 1e-9 (compliant, Radau5
/// at 1e-12): with ε = 1e-5 the bound 1e-3 ε covers both with margin.
fn assert_mode_is_invariant<M: PoincareMap>(map: &M, z: &[f64], modes: &FloquetModes) {
    let eps = 1e-5;
    for m in &modes.modes {
        let start: Vec<f64> = z
            .iter()
            .zip(&m.vector)
            .map(|(a, v)| a + eps * v.re)
            .collect();
        let MapOutcome::Step { z: image, .. } = map.apply(&start, false).unwrap() else {
            panic!("stride along a mode fails")
        };
        let err = image
            .iter()
            .zip(z)
            .zip(&m.vector)
            .map(|((s, a), v)| (s - a - eps * (m.multiplier * v).re).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-3 * eps, "λ = {}: defect {err:e}", m.multiplier);
    }
}

fn check_walker_modes<M: PoincareMap>(map: &M, seed: &[f64], labels: &[&str]) {
    let fp = find_fixed_point(map, seed, &FixedPointOptions::default()).unwrap();
    let modes = &fp.modes;
    let names: Vec<&str> = modes.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, labels);
    assert!(modes.max_residual() <= RESIDUAL_TOL);
    for m in &modes.modes {
        assert!(residual(&fp.jacobian, m.multiplier, &m.vector) <= RESIDUAL_TOL);
    }
    // the same multipliers as the fixed point's (nalgebra), in the same order
    for (m, z) in modes.modes.iter().zip(&fp.eigenvalues) {
        assert!(
            (m.multiplier - z).norm() <= EIG_AGREEMENT_TOL * fp.jacobian.norm(),
            "{} vs {z}",
            m.multiplier
        );
    }
    assert_mode_is_invariant(map, &fp.z, modes);
}

#[test]
fn simplest_walker_modes() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let map = StrideMap::new(&w, StrideOptions::default());
    check_walker_modes(&map, &w.seed(), &["θ", "θ̇"]);
}

#[test]
fn compass_walker_modes() {
    for g in [0.007, 0.012] {
        let w = CompassWalker::report_d5_1(g).unwrap();
        let map = StrideMap::new(&w, StrideOptions::default());
        check_walker_modes(&map, &w.seed(), &["θ", "θ̇", "φ̇"]);
    }
}

#[test]
fn compliant_walker_modes() {
    let gamma = 0.009;
    let w = CompliantWalker::new(CompliantParams::report_d5_1(gamma).unwrap());
    let o = CompliantOptions::new(1e-12, 1e-12, phs_core::ode::Method::Radau5).unwrap();
    // the default gait: rigid seed, 10 strides, Newton to 1e-9 at Radau5 1e-12
    let c = w.gait_at(gamma).unwrap().cycle;
    let modes = c.modes();
    assert_eq!(modes.modes.len(), 8);
    let names: Vec<&str> = modes.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["θ", "θ̇", "φ̇", "z", "ż", "v_s", "δ_st", "δ_sw"]);
    // the section mixes rad and m (entries up to ≈ 1e5 s⁻¹ in the contact rows): the residual
    // relative to ‖DS‖_F is still a few ε
    assert!(
        modes.max_residual() <= RESIDUAL_TOL,
        "{}",
        modes.max_residual()
    );
    for (m, z) in modes.modes.iter().zip(c.multipliers()) {
        assert!((m.multiplier - z).norm() <= EIG_AGREEMENT_TOL * c.fixed_point.jacobian.norm());
    }
    // the multipliers are the full map's, the frozen block is something else
    assert_eq!(c.multipliers(), &c.fixed_point.eigenvalues[..]);
    assert_eq!(c.frozen_block.jacobian.shape(), (2, 2));
    assert_eq!(
        c.frozen_block.eigenvalues,
        sorted_eigenvalues(&c.frozen_block.jacobian)
    );
    assert_mode_is_invariant(&CompliantMap::full(&w, o.clone()), &c.fixed_point.z, modes);
    // the reduced map names θ and θ̇ only
    let reduced = CompliantMap::reduced(&w, o, c.fixed_point.z.clone()).unwrap();
    let labels: Vec<String> = reduced.coordinates().into_iter().map(|c| c.name).collect();
    assert_eq!(labels, ["θ", "θ̇"]);
}
