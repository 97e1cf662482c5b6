//! The streaming samples reader against the whole-file reader: the same samples, bit for
//! bit, on valid files; an error exactly when the whole-file reader has one (the same
//! error for size and byte errors); and `walk_stream` equal to `walk`.

use orphanfree::io::{IoError, Reader, SampleStream, SamplesSyntax};
use orphanfree::{jittered_grid, walk, walk_stream, Diagram, Distance, Domain, MetricField, Tensor};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::PathBuf;

/// A file of its own under the temporary directory (tests run in parallel).
fn temp_file(name: &str, bytes: &[u8]) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("orphanfree-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("{k}-{name}"));
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Every batch of the stream, concatenated, or its error.
fn streamed(bytes: &[u8], batch: usize, max_bytes: u64) -> Result<Vec<[f64; 2]>, IoError> {
    let mut out = Vec::new();
    for b in SampleStream::new(bytes, "s.json", max_bytes).batch_size(batch) {
        let b = b?;
        assert!(!b.is_empty() && b.len() <= batch, "batch of {} for {batch}", b.len());
        out.extend(b);
    }
    Ok(out)
}

fn bits(v: &[[f64; 2]]) -> Vec<[u64; 2]> {
    v.iter().map(|p| p.map(f64::to_bits)).collect()
}

/// The two readers agree on `bytes` (see the file docs).
fn agree(name: &str, bytes: &[u8], batch: usize) {
    let path = temp_file(name, bytes);
    let whole = Reader::new().samples(&path);
    let stream = Reader::new()
        .sample_stream(&path)
        .and_then(|s| s.batch_size(batch).collect::<Result<Vec<_>, _>>());
    let _ = std::fs::remove_file(&path);
    match (whole, stream) {
        (Ok(a), Ok(b)) => assert_eq!(bits(&a), bits(&b.concat()), "{:?}", String::from_utf8_lossy(bytes)),
        (Err(a), Err(b)) => {
            if matches!(a, IoError::NotJson { .. } | IoError::TooLarge { .. }) {
                assert_eq!(a.to_string(), b.to_string());
            } else {
                assert!(matches!(b, IoError::Samples { .. }), "{b}");
            }
        }
        (a, b) => panic!(
            "the readers disagree on {:?}: whole {a:?}, stream {b:?}",
            String::from_utf8_lossy(bytes)
        ),
    }
}

/// A coordinate with any bits that make a finite `f64` (tiny, huge, negative zero).
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        0.0..1.0f64,
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE / 3.0),
    ]
}

/// A number as a person or another program may write it.
fn spelt(x: f64, style: u8) -> String {
    match style % 4 {
        0 => format!("{x:?}"),
        1 => format!("{x:e}"),
        2 => format!("{x:.3}"),
        _ => format!("{x:E}"),
    }
}

fn samples_text(points: &[[f64; 2]], styles: &[u8], ws: &str) -> String {
    let mut s = format!("{ws}{{{ws}\"samples\"{ws}:{ws}[");
    for (k, p) in points.iter().enumerate() {
        let st = styles.get(k).copied().unwrap_or(0);
        if k > 0 {
            s.push_str(&format!("{ws},{ws}"));
        }
        s.push_str(&format!(
            "[{ws}{}{ws},{ws}{}{ws}]",
            spelt(p[0], st),
            spelt(p[1], st / 4)
        ));
    }
    s.push_str(&format!("{ws}]{ws}}}{ws}"));
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, rng_seed: RngSeed::Fixed(4), ..ProptestConfig::default() })]

    #[test]
    fn valid_files_read_the_same(
        points in prop::collection::vec([coordinate(), coordinate()], 0..300),
        styles in prop::collection::vec(any::<u8>(), 0..300),
        ws in prop_oneof![Just(""), Just(" "), Just("\n"), Just(" \t\r\n ")],
        batch in 1usize..70,
    ) {
        let text = samples_text(&points, &styles, ws);
        agree("valid.json", text.as_bytes(), batch);
        let read = streamed(text.as_bytes(), batch, u64::MAX).unwrap();
        if styles.iter().all(|&s| s % 16 == 0) {
            prop_assert_eq!(bits(&read), bits(&points));
        }
    }

    #[test]
    fn truncated_files_are_rejected_alike(
        points in prop::collection::vec([0.0..1.0f64, 0.0..1.0f64], 0..40),
        cut in any::<prop::sample::Index>(),
    ) {
        let text = samples_text(&points, &[], " ");
        let cut = cut.index(text.len() + 1);
        agree("cut.json", &text.as_bytes()[..cut], 7);
    }

    #[test]
    fn mutated_files_are_read_alike(
        points in prop::collection::vec([0.0..1.0f64, 0.0..1.0f64], 1..40),
        edits in prop::collection::vec((any::<prop::sample::Index>(), 0u8..4, prop::sample::select(
            b"{}[],:\"-+.eE0123456789 \n\tx\\u\x00\x80\xc3\xff".to_vec())), 1..4),
    ) {
        let mut bytes = samples_text(&points, &[], " ").into_bytes();
        for (at, op, b) in edits {
            let i = at.index(bytes.len() + 1);
            match op {
                0 if i < bytes.len() => { bytes.remove(i); }
                1 if i < bytes.len() => bytes[i] = b,
                _ => bytes.insert(i, b),
            }
        }
        agree("mutated.json", &bytes, 5);
    }
}

#[test]
fn rejects_what_the_whole_file_reader_rejects() {
    let cases: &[&[u8]] = &[
        b"",
        b"   ",
        b"[]",
        b"{}",
        b"{\"samples\": null}",
        b"{\"samples\": [[0.1, 0.2]], \"extra\": 1}",
        b"{\"extra\": 1, \"samples\": []}",
        b"{\"samples\": [], \"samples\": []}",
        b"{\"samples\": [[0.1, 0.2, 0.3]]}",
        b"{\"samples\": [[0.1]]}",
        b"{\"samples\": [[]]}",
        b"{\"samples\": [[1e400, 0]]}",
        b"{\"samples\": [[-1e309, 0]]}",
        b"{\"samples\": [[1.8e308, 0]]}",
        b"{\"samples\": [[01, 0]]}",
        b"{\"samples\": [[1., 0]]}",
        b"{\"samples\": [[.5, 0]]}",
        b"{\"samples\": [[+1, 0]]}",
        b"{\"samples\": [[NaN, 0]]}",
        b"{\"samples\": [[0, 0],]}",
        b"{\"samples\": [,[0, 0]]}",
        b"{\"samples\": [], }",
        b"{\"samples\": []} x",
        b"{\"samples\": []}{}",
        b"{\"samples\": [[0, 0]]",
        b"{\"samp\\u006ces\": [[0.5, 0.25]]}",
        b"{\"samples\\ud800\": []}",
        b"{\"sa\tmples\": []}",
        b"{\"\xc3\xa9\": []}",
        b"{\"\xc3\": []}",
        b"{\"samples\": [[0, 0]]}\n\x80",
        b"{\"samples\": [[0, 0]]}\x00",
        b"\xef\xbb\xbf{\"samples\": []}",
        b"{\"samples\": [[0, 0]]} \n\t\r",
        b"{\"samples\": [[1.7976931348623158e308, -0], [1e-400, 123456789012345678901234567890]]}",
        b"{\"samples\": [[9007199254740993, -9007199254740993]]}",
    ];
    for (k, bytes) in cases.iter().enumerate() {
        for batch in [1, 2, 65_536] {
            agree(&format!("case{k}.json"), bytes, batch);
        }
    }
}

#[test]
fn errors_name_the_line_column_and_what_was_expected() {
    let e = streamed(b"{\"samples\": [\n  [0.5, 0.5],\n  [0.5, 0.5, 1]\n]}", 4, u64::MAX).unwrap_err();
    match &e {
        IoError::Samples {
            line, column, syntax, ..
        } => {
            assert_eq!((*line, *column), (3, 12));
            assert_eq!(*syntax, SamplesSyntax::Coordinates { sample: 1, found: 3 });
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("s.json") && e.to_string().contains("line 3 column 12"),
        "{e}"
    );
    let e = streamed(b"{\"samples\": [[0.5, 0.5]]\n, \"x\": 2}", 4, u64::MAX).unwrap_err();
    assert!(
        e.to_string().contains("line 2 column 3") && e.to_string().contains("unknown field `x`"),
        "{e}"
    );
    let e = streamed(b"{\"samples\": [[0.5 0.5]]}", 4, u64::MAX).unwrap_err();
    assert!(
        e.to_string()
            .contains("expected `,` between the coordinates, found `0`"),
        "{e}"
    );
}

#[test]
fn the_size_limit_holds_for_streams_and_files() {
    let text = samples_text(&vec![[0.5, 0.5]; 5000], &[], " ");
    let e = streamed(text.as_bytes(), 100, 1000).unwrap_err();
    assert!(matches!(e, IoError::TooLarge { limit: 1000, .. }), "{e}");
    let path = temp_file("large.json", text.as_bytes());
    let e = Reader::new().max_bytes(1000).sample_stream(&path).err().unwrap();
    assert!(matches!(e, IoError::TooLarge { limit: 1000, .. }), "{e}");
    // a syntax error early does not hide the limit (as when the whole file is read)
    let mut bad = b"{\"samples\": [[x".to_vec();
    bad.extend_from_slice(text.as_bytes());
    let e = streamed(&bad, 100, 1000).unwrap_err();
    assert!(matches!(e, IoError::TooLarge { .. }), "{e}");
    assert_eq!(streamed(text.as_bytes(), 100, text.len() as u64).unwrap().len(), 5000);
}

#[test]
fn walk_stream_equals_walk_in_any_batches() {
    let sites = vec![[0.45, 0.5], [0.55, 0.5], [0.2, 0.8]];
    let metric = MetricField::PerSite(vec![
        Tensor::new(1.0, 0.0, 50.0).unwrap(),
        Tensor::new(50.0, 0.0, 1.0).unwrap(),
        Tensor::new(3.0, 1.0, 2.0).unwrap(),
    ]);
    let d = Diagram::new(Distance::LabelleShewchuk, Domain::unit(), sites, metric).unwrap();
    let samples = jittered_grid(d.domain(), 60, 3);
    let whole = walk(&d, &samples, |_| {}).unwrap();
    assert!(!whole.no_violation());
    for batch in [1, 17, 1024, 5000] {
        let mut found = Vec::new();
        let mut done = Vec::new();
        let summary = walk_stream(
            &d,
            samples
                .chunks(batch)
                .map(|c| Ok::<_, orphanfree::InputError>(c.to_vec())),
            |v| found.push(v),
            |n| done.push(n),
        )
        .unwrap();
        assert_eq!(done.last(), Some(&samples.len()));
        assert_eq!(summary.with_violations(found), whole);
    }
    // an invalid sample is named by its index in the whole stream
    let mut bad = samples.clone();
    bad[70] = [2.0, 0.5];
    let e = walk_stream(
        &d,
        bad.chunks(16).map(|c| Ok::<_, orphanfree::InputError>(c.to_vec())),
        |_| {},
        |_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("sample 70"), "{e}");
}
