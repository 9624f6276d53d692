//! One Monte Carlo draw of each of the study's controllers on the scenario (designs/scenario.ron,
//! 60 s at 1 kHz on the full model with panel, slosh, uncertainty and noise): the run of
//! `xtask evaluate --monte-carlo` per controller and draw, with its metrics. The controller
//! files are read from `controllers/` (`cargo xtask evaluate` writes them).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use formats::ControllerFile;
use sim::run::{RunOptions, Setup};
use sim::scenario::Scenario;
use std::hint::black_box;

fn draw(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let setup = Setup::new(Scenario::load(&root.join("designs/scenario.ron")).unwrap()).unwrap();
    let options = RunOptions {
        draw: 1,
        ..RunOptions::default()
    };
    let mut group = c.benchmark_group("monte_carlo_draw");
    group.sample_size(10);
    for name in ["mbpd", "mbpd_hinf", "lpv_hinf"] {
        let path = root.join(format!("controllers/{name}.controller.ron"));
        let file = ControllerFile::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run `cargo xtask evaluate` first)", path.display()));
        group.bench_function(name, |b| {
            b.iter(|| {
                setup
                    .run_metrics(name, black_box(&file), black_box(&options))
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, draw);
criterion_main!(benches);
