//! The stride map is integrated by any method of phs-core's one method enum: Garcia's published
//! fixed point of the simplest walker (γ = 0.009, 9 printed decimals) with Dopri5, Radau5 and
//! the variable-order BDF at rtol = atol = 1e-11, and the same stride-map Jacobian (by
//! sensitivities) to the integration accuracy.

use gait_limit_cycle::{
    FixedPointOptions, SimplestWalker, StrideMap, StrideOptions, find_fixed_point,
};
use phs_core::ode::Method;

/// Garcia et al. (1998), γ = 0.009, long-period gait, printed with 9 decimals.
const GARCIA_LONG: [f64; 2] = [0.200_310_900, -0.199_832_473];
/// Half a unit of the 9th decimal plus the fixed-point tolerance of the methods (1e-10).
const GARCIA_TOL: f64 = 1e-9;
/// Sensitivity Jacobians of different methods at rtol 1e-11: entries of order 1, global
/// errors ≲ 1e-8.
const JACOBIAN_TOL: f64 = 1e-7;

#[test]
fn every_method_finds_garcias_fixed_point() {
    let w = SimplestWalker::garcia_1998(0.009).unwrap();
    let mut jacobians = Vec::new();
    for method in [Method::Dopri5, Method::Radau5, Method::Bdf] {
        let opts = StrideOptions {
            method,
            ..StrideOptions::default()
        };
        let map = StrideMap::new(&w, opts);
        let fp = find_fixed_point(&map, &w.seed(), &FixedPointOptions::default()).unwrap();
        for k in 0..2 {
            assert!(
                (fp.z[k] - GARCIA_LONG[k]).abs() < GARCIA_TOL,
                "{method:?}: z[{k}] = {}",
                fp.z[k]
            );
        }
        jacobians.push(fp.jacobian);
    }
    for j in &jacobians[1..] {
        assert!(
            (j - &jacobians[0]).amax() < JACOBIAN_TOL,
            "{j} vs {}",
            jacobians[0]
        );
    }
}
