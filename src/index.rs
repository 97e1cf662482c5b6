//! Site and triangle indices stored in 32 bits.
//!
//! Neighborhoods, grids, nets and meshes keep indices as `u32` to halve their memory.
//! `Diagram::new` refuses more than [`MAX_ITEMS`] sites and `Mesh::new` more than that
//! many vertices or triangles, so every index the crate stores fits, and [`compact`] is
//! the one conversion from `usize`.

/// The most sites, mesh vertices or mesh triangles an input may have: `u32::MAX - 1`, so
/// that every index fits in a `u32` and `u32::MAX` stays free as a "none" marker.
pub const MAX_ITEMS: usize = u32::MAX as usize - 1;

/// `i` as a stored index. Every site, vertex and triangle index is below [`MAX_ITEMS`]
/// (checked when the diagram or mesh is built), and so is a count of them; a value
/// above `u32::MAX` would be a bug, and stops the program rather than wrap.
#[inline]
pub(crate) fn compact(i: usize) -> u32 {
    u32::try_from(i).expect("a site or triangle index above the input limit: this is a bug in orphanfree")
}

/// `Err(count)` when `count` items are more than [`MAX_ITEMS`].
pub(crate) fn within_limit(count: usize) -> Result<(), usize> {
    if count > MAX_ITEMS {
        Err(count)
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_keeps_u32_max_free_and_every_index_below_it_converts() {
        assert_eq!(within_limit(MAX_ITEMS), Ok(()));
        assert_eq!(within_limit(MAX_ITEMS + 1), Err(MAX_ITEMS + 1));
        assert_eq!(compact(MAX_ITEMS), u32::MAX - 1);
        assert_eq!(compact(7), 7);
    }

    #[test]
    fn inputs_above_the_limit_are_refused_with_the_count_and_the_limit() {
        let e = crate::InputError::TooManySites { count: MAX_ITEMS + 1 };
        assert_eq!(
            e.to_string(),
            format!(
                "sites: {} given, at most {MAX_ITEMS} are supported; split the domain",
                MAX_ITEMS + 1
            )
        );
        let e = crate::MeshError::TooLarge {
            what: "triangles",
            count: MAX_ITEMS + 5,
        };
        assert!(
            e.to_string().starts_with(&format!("{} triangles given", MAX_ITEMS + 5)),
            "{e}"
        );
    }
}
