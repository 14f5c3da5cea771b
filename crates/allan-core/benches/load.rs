//! Speed of the text loader on a 3-hour run at 250 Hz: 2.7 M rows x 8 columns of integer
//! code increments (seeded), written once to a temporary CSV (about 89 MB), then loaded.

use std::hint::black_box;
use std::io::Write;

use allan_core::load::{Format, TextOptions, load};
use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};

const ROWS: usize = 2_700_000;
const COLUMNS: usize = 8;

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(out, "gx,gy,gz,ax,ay,az,t1,t2").unwrap();
    for _ in 0..ROWS {
        let row: Vec<String> = (0..COLUMNS)
            .map(|_| rng.random_range(-300i32..=300).to_string())
            .collect();
        writeln!(out, "{}", row.join(",")).unwrap();
    }
    out.flush().unwrap();
    drop(out);
    let mut g = c.benchmark_group("load");
    g.sample_size(10);
    g.bench_function("csv 2.7M rows x 8 integer columns", |b| {
        b.iter(|| {
            let t = load(&path, &Format::Text, &TextOptions::default(), &[], None).unwrap();
            black_box(t.columns.len())
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
