//! The paper's LPV/H∞ design (`designs/lpv_hinf.ron`: PSM to m = 4, 16 vertices, 33 LMIs,
//! the weights (49)) from the design file to certified vertex controllers (target: under
//! 10 s on the 2-core reference machine).

use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use formats::Design;
use synth::pipeline::synthesize_design;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/lpv_hinf.ron");
    let design = Design::load(&path).expect("designs/lpv_hinf.ron loads");
    let mut group = c.benchmark_group("lpv");
    group.sample_size(10).measurement_time(Duration::from_secs(60));
    group.bench_function("paper_lpv_hinf_16_vertices", |b| {
        b.iter(|| {
            synthesize_design(&design, &formats::Toolchain::new("", ""))
                .expect("the paper's LPV design synthesises")
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
