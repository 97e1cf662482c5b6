//! Asymmetric epsilon-nets, sigma and the theorems (work in progress).
