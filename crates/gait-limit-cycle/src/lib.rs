#![doc = include_str!("../README.md")]
#![deny(missing_docs)]

mod analysis;
pub mod compliant;
mod engine;
mod error;
mod floquet;
mod flow;
mod hybrid;
mod lienard_check;
mod limit_cycle;
mod oscillators;
mod passivity;
mod poincare;
mod walkers;

pub use analysis::{
    BasinCell, BasinCriterion, BasinGrid, Bifurcation, BifurcationKind, Branch, BranchPoint,
    ContinuationOptions, ConvergenceRule, DiagramColumn, MAX_BASIN_CELLS, MAX_CONTINUATION_POINTS,
    RadialBasin, RadialBasinOptions, ScanOptions, basin_aspect_ratio, basin_cell,
    basin_of_attraction, bifurcation_diagram, continue_branch, largest_disturbance, radial_basin,
    scan_and_bisect,
};
pub use engine::{
    SettleOptions, StepDown, StepDownScan, WalkReport, Walker, WalkerOutcome, basin_of_starts,
    bisect_transition, settle, step_down_robustness, step_down_scan, trial, trial_observed, walk,
};
pub use error::{Error, Result};
pub use floquet::{FloquetMode, FloquetModes, SectionCoordinate};
pub use flow::{AsOde, Autonomous, central_difference_jacobian};
pub use hybrid::{
    FailureMode, GuardAction, HybridSystem, MAX_TRAJECTORY_SAMPLES, Samples, Stride, StrideOptions,
    StrideOutcome, saltation, simulate_stride, stride_trajectory,
};
pub use lienard_check::{
    ConditionCheck, LienardDomain, LienardReport, MAX_LIENARD_INTERVALS, MAX_LIENARD_X,
    check_lienard,
};
pub use limit_cycle::{
    CycleOptions, LimitCycle, MAX_CYCLE_SAMPLES, Section, cycle_extremes, find_limit_cycle,
};
/// The nalgebra this crate's API uses (its matrices and vectors), so that a dependent crate
/// needs no version-matched nalgebra of its own: `use gait_limit_cycle::nalgebra::DVector;`.
pub use nalgebra;
pub use oscillators::{
    DualFn, Lienard, OscillatorParams, Rayleigh, VanDerPol, rayleigh_to_van_der_pol_residual,
};
pub use passivity::{
    Adaptation, CriticalGain, CrossingKind, KYP_TOL, LurieOscillator, MAX_LTI_ENTRY, PassiveLti,
};
pub use phs_core::ode::Direction;
pub use poincare::{
    Differences, FD_STEP, FixedPoint, FixedPointOptions, Iterated, JacobianMethod, MapOutcome,
    PeriodOptions, Periodicity, PoincareMap, SectionChart, StrideMap, Walk, detect_period,
    difference_jacobian, find_fixed_point, next_point, period_of_points, sorted_eigenvalues,
};
pub use walkers::{
    CompassParams, CompassWalker, FALL, HEEL_STRIKE, SCUFF_FRACTION, SimplestWalker,
    min_strike_angle,
};
