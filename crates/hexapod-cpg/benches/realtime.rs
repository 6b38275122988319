//! Real-time factor of each leg concept: one simulated second of open-loop tripod running
//! (criterion reports the wall time; RTF = 1 s / that time), with the default DOPRI5 (rtol
//! 1e-5) and with the ROS2 Rosenbrock-W integrator at the 0.25 ms step that meets the 1 %
//! accuracy of `docs/performance.md` ("Hexapod"). Short measurement for 2 cores.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod_cpg::{Hexapod, Integrator, LegConcept, RunOptions};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("hexapod_simulated_second");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    for concept in LegConcept::ALL {
        let hex = Hexapod::preset(concept).expect("valid hexapod");
        let opts = RunOptions {
            duration: 1.0,
            settle: 0.5,
            ..RunOptions::default()
        };
        g.bench_function(format!("concept_{}", concept.number()), |b| {
            b.iter(|| hex.run(&opts).expect("run"))
        });
        let ros2 = RunOptions {
            integrator: Integrator::LinearlyImplicit { step: 2.5e-4 },
            ..opts
        };
        g.bench_function(format!("concept_{}_ros2_0.25ms", concept.number()), |b| {
            b.iter(|| hex.run(&ros2).expect("run"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
