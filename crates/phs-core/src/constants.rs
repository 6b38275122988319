//! Physical constants shared by every crate of the workspace.

/// Standard gravity g₀ = 9.806 65 m/s² (exact by definition: 3rd CGPM, 1901; ISO 80000-3).
///
/// The one value of g in the workspace: every model whose gravity is a parameter (the walkers of
/// `gait-limit-cycle`, the hexapod and multibody models of `hexapod-cpg`) takes it as the
/// default, and the crates that depend on no workspace crate (`screw-zmp`, `human-gait-data`)
/// define a constant of the same name and value, checked equal to this one by a test of the
/// workspace. Report D5.1 prints no value of g: its walker (§2.2) lists the masses, the leg
/// length and the foot radius only, so the value is a choice of ours, not a reproduction.
pub const STANDARD_GRAVITY: f64 = 9.806_65;
