//! The `json` target: arbitrary bytes to the JSON readers.

/// The fuzz target's body: `parse_input` and `parse_samples` never panic (the harness
/// catches panics), and a parsed diagram finds every site nearest to itself, alone (a
/// site is at distance 0 from itself and, the sites being distinct and the tensors
/// positive definite, at a positive distance from every other site).
///
/// Bytes that are not UTF-8 are read lossily, so every input reaches the parser.
/// Returns whether `parse_input` accepted the bytes (and the diagram was checked).
pub fn check(data: &[u8]) -> bool {
    let text = String::from_utf8_lossy(data);
    let _ = orphanfree::io::parse_samples(&text);
    let Ok(input) = orphanfree::io::parse_input(&text) else {
        return false;
    };
    let d = &input.diagram;
    assert!(!d.sites().is_empty(), "a parsed diagram has sites");
    // bound the work per input: a long site list costs O(n) per query in brute force
    for (i, &s) in d.sites().iter().enumerate().take(64) {
        let owners = d
            .nearest_sites(s)
            .unwrap_or_else(|e| panic!("site {i} {s:?} rejected as a query point: {e}"));
        assert!(
            owners.contains(&i),
            "site {i} {s:?} is not among its own nearest sites {owners:?}"
        );
        assert_eq!(owners, vec![i], "site {i} {s:?} ties with another site");
        assert_eq!(
            owners,
            d.nearest_sites_brute(s).unwrap(),
            "site {i}: nearest_sites against brute force"
        );
    }
    true
}
