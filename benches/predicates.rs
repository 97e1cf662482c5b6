//! One distance comparison three ways: plain `f64` (not exact, the baseline), the
//! filtered predicate, and exact-only. Run: `cargo bench --bench predicates`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use orphanfree::arith::stage_counts;
use orphanfree::internals::{reset_stage_counts, with_exact_only};
use orphanfree::metric::{TensorAt, TensorSource};
use orphanfree::predicates::gap_sign;
use orphanfree::{Sign, Tensor};
use std::hint::black_box;

struct Case {
    p: [f64; 2],
    v: [f64; 2],
    w: [f64; 2],
    tv: TensorAt,
    tw: TensorAt,
    raw: [[f64; 3]; 2],
}

fn cases(n: usize) -> Vec<Case> {
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let mut t = || {
                let (a, c) = (0.1 + 10.0 * r(), 0.1 + 10.0 * r());
                let b = (2.0 * r() - 1.0) * 0.9 * (a * c).sqrt();
                Tensor::new(a, b, c).unwrap()
            };
            let (t1, t2) = (t(), t());
            Case {
                p: [r(), r()],
                v: [r(), r()],
                w: [r(), r()],
                raw: [t1.entries(), t2.entries()],
                tv: TensorAt::new(TensorSource::Plain(t1)),
                tw: TensorAt::new(TensorSource::Plain(t2)),
            }
        })
        .collect()
}

fn plain_f64(c: &Case) -> Sign {
    let d = |q: [f64; 3], s: [f64; 2]| {
        let (x, y) = (c.p[0] - s[0], c.p[1] - s[1]);
        q[0] * x * x + 2.0 * q[1] * x * y + q[2] * y * y
    };
    let g = d(c.raw[1], c.w) - d(c.raw[0], c.v);
    if g > 0.0 {
        Sign::Positive
    } else if g < 0.0 {
        Sign::Negative
    } else {
        Sign::Zero
    }
}

fn bench(crit: &mut Criterion) {
    let cases = cases(1024);
    let mut g = crit.benchmark_group("distance_comparison");
    g.throughput(Throughput::Elements(cases.len() as u64));
    g.bench_function("plain_f64", |b| {
        b.iter(|| cases.iter().map(|c| plain_f64(black_box(c)) as u8 as u64).sum::<u64>())
    });
    g.bench_function("filtered", |b| {
        b.iter(|| {
            cases
                .iter()
                .map(|c| gap_sign(black_box(c.p), c.v, &c.tv, c.w, &c.tw) as u8 as u64)
                .sum::<u64>()
        })
    });
    g.bench_function("exact_only", |b| {
        b.iter(|| {
            with_exact_only(|| {
                cases
                    .iter()
                    .map(|c| gap_sign(black_box(c.p), c.v, &c.tv, c.w, &c.tw) as u8 as u64)
                    .sum::<u64>()
            })
        })
    });
    g.finish();
    reset_stage_counts();
    for c in &cases {
        black_box(gap_sign(c.p, c.v, &c.tv, c.w, &c.tw));
    }
    let s = stage_counts();
    println!(
        "stages on {} random comparisons: static filter {}, dynamic filter {}, exact {}",
        s.total(),
        s.static_filter,
        s.filter,
        s.exact
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
