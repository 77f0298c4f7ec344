//! Shared helpers of the rins host-in-the-loop and long physics campaigns.
//!
//! The campaigns live in `tests/tests/`; they run optimised (`[profile.test] opt-level = 3`).
#![forbid(unsafe_code)]
