//! Times the rightmost characteristic roots of the Sec 3.3 example at (Γ, τ, ω) = (800, 0.4, 10)
//! and measures their accuracy against a fine collocation (N = 96, Newton-refined), for a range
//! of collocation sizes N.
//!
//! `cargo run --release -p lacs-lti --example dde_roots -- [COUNT] [REPS] [N ...]`
//! prints one CSV line per N: the largest distance of the COUNT (default 10) rightmost roots from
//! the reference roots, the largest residual σ_min(Δ(λ)), and the median CPU and wall time per
//! call over REPS (default 40) batches of 25 calls (CPU time: this thread's,
//! `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`). The reference roots go to standard error.

use lacs_lti::examples::scalar_l1_example;
use lacs_lti::rightmost_roots;
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds of CPU time this thread has used (`CLOCK_THREAD_CPUTIME_ID`).
fn thread_cpu_ns() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64)
}

/// Calls per timed batch (the kernel's CPU-time counter advances in scheduler ticks).
const BATCH: usize = 25;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parse = |i: usize, default: usize| {
        args.get(i).map_or(default, |s| {
            s.parse().unwrap_or_else(|_| {
                eprintln!("dde_roots: argument {} (`{s}`) is not a count", i + 1);
                std::process::exit(2)
            })
        })
    };
    let count = parse(0, 10);
    let reps = parse(1, 40).max(1);
    let ns: Vec<usize> = if args.len() > 2 {
        (2..args.len()).map(|i| parse(i, 0)).collect()
    } else {
        vec![8, 10, 12, 14, 16, 20, 24, 32]
    };
    let sys = scalar_l1_example(800.0, 0.4, 10.0);
    let reference = rightmost_roots(&sys, count, 96).expect("reference roots");
    println!("N,count,max_error,max_residual,median_cpu_us,median_wall_us");
    for n in ns {
        let roots = match rightmost_roots(&sys, count, n) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("dde_roots: N = {n}: {e}");
                std::process::exit(2)
            }
        };
        let err = roots
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a.value() - b.value()).norm())
            .fold(0.0, f64::max);
        let err = if roots.len() < reference.len() {
            f64::INFINITY
        } else {
            err
        };
        let res = roots.iter().map(|r| r.residual).fold(0.0, f64::max);
        let (mut cpu, mut wall): (Vec<f64>, Vec<f64>) = (0..reps)
            .map(|_| {
                let (c0, t) = (thread_cpu_ns(), Instant::now());
                for _ in 0..BATCH {
                    black_box(rightmost_roots(black_box(&sys), count, n).ok());
                }
                let w = t.elapsed().as_secs_f64() * 1e6 / BATCH as f64;
                let c = match (c0, thread_cpu_ns()) {
                    (Some(a), Some(b)) => (b - a) * 1e-3 / BATCH as f64,
                    _ => w,
                };
                (c, w)
            })
            .unzip();
        cpu.sort_by(f64::total_cmp);
        wall.sort_by(f64::total_cmp);
        println!(
            "{n},{count},{err:.3e},{res:.3e},{:.1},{:.1}",
            cpu[cpu.len() / 2],
            wall[wall.len() / 2]
        );
    }
    for r in &reference {
        eprintln!("{:.15} {:+.15}i  residual {:.1e}", r.re, r.im, r.residual);
    }
}
