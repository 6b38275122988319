//! Independent checks of the numbers that docs/errata/hexapod-cpg.md and docs/models/hexapod.md
//! derive for report §2.3 (the report prints no formula there, so there is no erratum to check;
//! what is checked are the estimates our explanations of the differences rest on). Each number
//! is recomputed from the built model's kinematics and spring constants, not from the constants
//! the documents quote.

use hexapod_cpg::{Hexapod, HexapodParams, HipMap, JointKind, Leg, LegConcept};
use nalgebra::{Isometry3, Vector3};

fn hexapod(concept: LegConcept, k_leg: f64) -> Hexapod {
    let mut p = HexapodParams::new(concept);
    p.leg_stiffness = k_leg;
    Hexapod::tripod(
        p,
        6.0,
        Hexapod::NOMINAL_AMPLITUDE_RAD,
        HipMap::hexapod_default(),
    )
    .expect("the default hexapod builds")
}

/// World positions of a point of `body` (body coordinates `p`) with every joint at `q` and the
/// base at the identity.
fn point_at(hex: &Hexapod, q: &[f64], body: usize, p: &nalgebra::Point3<f64>) -> Vector3<f64> {
    let mb = hex.multibody();
    let pos = mb.position(&Isometry3::identity(), q);
    let vel = vec![0.0; mb.nv()];
    let kin = mb.kinematics(&pos, &vel);
    mb.point_position(&kin, body, p).coords
}

/// The bodies of a leg's chain, from its foot body up to (not including) the base.
fn chain(hex: &Hexapod, leg: Leg) -> Vec<usize> {
    let bodies = hex.multibody().bodies();
    let (mut b, _) = hex.foot(leg);
    let mut out = Vec::new();
    while b > 0 {
        out.push(b);
        b = bodies[b - 1].parent;
    }
    out
}

/// The knee of concept 3 (docs/models/hexapod.md, "Body and legs"): the revolute leg joint about
/// the leg's y axis whose spring scales with k_leg. Returns its body index.
fn knee(hex: &Hexapod, twice: &Hexapod) -> usize {
    let (a, b) = (hex.multibody().bodies(), twice.multibody().bodies());
    let found: Vec<usize> = chain(hex, Leg::L1)
        .into_iter()
        .filter(|&i| {
            let (x, y) = (&a[i - 1], &b[i - 1]);
            x.kind == JointKind::Revolute
                && x.spring.stiffness > 0.0
                && (y.spring.stiffness / x.spring.stiffness - 2.0).abs() < 1e-12
                && x.axis.y.abs() > x.axis.x.abs()
        })
        .collect();
    assert_eq!(found.len(), 1, "concept 3 has one knee per leg: {found:?}");
    found[0]
}

/// The concept-3 knee buckling estimate of docs/errata/hexapod-cpg.md: under a tripod's share
/// of the weight, m g / 3 on one foot, the knee deflects statically by (m g/3) d / k_knee with
/// d the lever arm of the vertical foot force about the knee axis; the page prints d = 0.028 m,
/// k_knee = 2 k_leg d² and 0.58 rad at k_leg = 300 N/m.
#[test]
fn knee_lever_arm_and_static_deflection_of_concept_3() {
    /// Half a unit of the printed 0.028 m.
    const ARM_PRINTED: (f64, f64) = (0.028, 0.0005);
    /// Half a unit of the printed 0.58 rad.
    const DEFLECTION_PRINTED: (f64, f64) = (0.58, 0.005);
    /// Round-off of the stiffness scaling k_knee = n k_leg d² (n = 2 load-bearing springs).
    const SCALING_RTOL: f64 = 1e-9;
    let k_leg = 300.0;
    let hex = hexapod(LegConcept::Knee, k_leg);
    let twice = hexapod(LegConcept::Knee, 2.0 * k_leg);
    let mb = hex.multibody();
    let kb = knee(&hex, &twice);
    let q = vec![0.0; mb.joint_count()];
    // the knee axis in the world and a point on it (the joint frame's origin)
    let pos = mb.position(&Isometry3::identity(), &q);
    let kin = mb.kinematics(&pos, &vec![0.0; mb.nv()]);
    let axis = kin.pose[kb].rotation * mb.bodies()[kb - 1].axis.into_inner();
    let origin = kin.pose[kb].translation.vector;
    let (fb, fp) = hex.foot(Leg::L1);
    let r = point_at(&hex, &q, fb, &fp) - origin;
    // torque of a vertical unit force at the foot about the knee axis: a · (r × z)
    let arm = axis.dot(&r.cross(&Vector3::z())).abs();
    assert!(
        (arm - ARM_PRINTED.0).abs() <= ARM_PRINTED.1,
        "lever arm {arm} m against the printed 0.028 m"
    );
    let k_knee = mb.bodies()[kb - 1].spring.stiffness;
    assert!(
        (k_knee - 2.0 * k_leg * arm * arm).abs() <= SCALING_RTOL * k_knee,
        "k_knee = {k_knee} N·m/rad against 2 k_leg d² = {}",
        2.0 * k_leg * arm * arm
    );
    let weight = hex.mass() * mb.gravity().norm();
    let theta = weight / 3.0 * arm / k_knee;
    assert!(
        (theta - DEFLECTION_PRINTED.0).abs() <= DEFLECTION_PRINTED.1,
        "static knee deflection {theta} rad against the printed 0.58 rad"
    );
    // the page's closed form m g/(3·2 k_leg d) is the same number
    let closed = weight / (3.0 * 2.0 * k_leg * arm);
    assert!((closed - theta).abs() <= SCALING_RTOL * theta);
}

/// The stride estimate of docs/models/hexapod.md ("Gait-parameter design study"): a tripod of
/// duty factor 1/2 moves the body by the foot's fore-aft sweep twice per CPG cycle, about
/// 4 L sin R per cycle, which the page prints as 1.6 m/s at R = 0.35 rad, ν = 6 Hz. Here the
/// sweep is measured on the built concept-1 leg by turning its fore-aft hip joint to ±R.
#[test]
fn tripod_stride_estimate_from_the_leg_kinematics() {
    /// Half a unit of the printed 1.6 m/s.
    const SPEED_PRINTED: (f64, f64) = (1.6, 0.05);
    let (amplitude, frequency) = (0.35, 6.0);
    let hex = hexapod(LegConcept::Slip, 3000.0);
    let mb = hex.multibody();
    for leg in [Leg::L1, Leg::L2, Leg::R3] {
        let (_, fore_aft) = hex.hip_joints(leg);
        let (fb, fp) = hex.foot(leg);
        let mut q = vec![0.0; mb.joint_count()];
        q[fore_aft - 1] = amplitude;
        let front = point_at(&hex, &q, fb, &fp);
        q[fore_aft - 1] = -amplitude;
        let back = point_at(&hex, &q, fb, &fp);
        let sweep = (front.x - back.x).abs();
        // the hip-to-foot length of the model against the page's L = 0.2 m
        q[fore_aft - 1] = 0.0;
        let foot = point_at(&hex, &q, fb, &fp);
        let hip_body = hex.hip_joints(leg).0;
        let pos = mb.position(&Isometry3::identity(), &q);
        let kin = mb.kinematics(&pos, &vec![0.0; mb.nv()]);
        let hip = kin.pose[hip_body].translation.vector;
        let length = (foot - hip).norm();
        // documented as 0.2 m; 5 mm covers the decoupler's offset below the hip
        assert!(
            (length - 0.2).abs() <= 0.005,
            "{leg:?}: hip-to-foot {length} m against the documented 0.2 m"
        );
        // the sweep of a rigid leg of length L turned by ±R about a horizontal axis
        assert!(
            sweep <= 2.0 * length * amplitude.sin() * (1.0 + 1e-9),
            "{leg:?}: the sweep {sweep} m exceeds 2 L sin R"
        );
        let speed = 2.0 * sweep * frequency;
        assert!(
            (speed - SPEED_PRINTED.0).abs() <= SPEED_PRINTED.1,
            "{leg:?}: stride speed {speed} m/s against the printed 1.6 m/s"
        );
    }
}
