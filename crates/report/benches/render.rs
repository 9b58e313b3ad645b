//! Cost of the output side for one long run: a two-panel figure of three 20 000-point series
//! each, and its 7-column CSV.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lacs_report::csv_out::write_columns;
use lacs_report::{Figure, LineStyle, Panel, Series, render_svg};

/// Number of samples in each series.
const N: usize = 20_000;

fn trajectory() -> (Vec<f64>, Vec<Vec<f64>>) {
    let t: Vec<f64> = (0..N).map(|i| i as f64 * 1e-3).collect();
    let columns = (1..=6)
        .map(|k| {
            t.iter()
                .map(|&t| (-0.2 * t).exp() * (k as f64 * 3.0 * t).sin())
                .collect()
        })
        .collect();
    (t, columns)
}

fn bench(c: &mut Criterion) {
    let (t, columns) = trajectory();
    let panel = |title: &str, cols: &[Vec<f64>]| {
        let mut p = Panel::new(title, "t [s]", "q [rad]");
        p.series = cols
            .iter()
            .enumerate()
            .map(|(i, y)| {
                let style = [LineStyle::Solid, LineStyle::Dashed, LineStyle::Markers][i % 3];
                Series::new(format!("q{}", i + 1), t.clone(), y.clone(), style)
            })
            .collect();
        p
    };
    let figure = Figure {
        title: "benchmark".into(),
        panels: vec![
            panel("joints 1-3", &columns[..3]),
            panel("joints 4-6", &columns[3..]),
        ],
    };
    c.bench_function("render_svg 2 panels x 3 series x 20k points", |b| {
        b.iter(|| render_svg(black_box(&figure)).map(|s| s.len()))
    });
    let mut all = vec![t.clone()];
    all.extend(columns);
    let header: Vec<String> = [
        "t_s", "q1_rad", "q2_rad", "q3_rad", "q4_rad", "q5_rad", "q6_rad",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    c.bench_function("write_columns 7 x 20k", |b| {
        b.iter(|| write_columns(black_box(&header), black_box(&all)).map(|s| s.len()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
