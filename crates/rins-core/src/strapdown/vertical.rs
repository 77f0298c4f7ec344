//! The vertical channel, docs/physics.md §3: free (diverges with the gravity gradient), held at a
//! reference height, or damped by a third-order loop on an external height reference.
//!
//! Damped loop (error e = h − h_ref): `ḣ = v_U − k1·e`, `v̇_U = a_U − k2·e − δa`,
//! `δȧ = k3·e`. With the free-air instability `+2ω_s²·e` its characteristic polynomial is
//! `s³ + k1 s² + (k2 − 2ω_s²) s + k3`; the gains put all three poles at −1/τ:
//! `k1 = 3/τ`, `k2 = 3/τ² + 2ω_s²`, `k3 = 1/τ³`.

use serde::{Deserialize, Serialize};

/// How the vertical channel is mechanised.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[serde(rename_all = "kebab-case")]
pub enum Vertical {
    /// Integrate v_U and h freely (unstable over long runs, as physics demands).
    Free,
    /// Height held at the reference, v_U = 0 (static and surface vehicles).
    #[default]
    Hold,
    /// Third-order loop on the external height reference with all poles at −1/τ.
    Damped {
        /// Loop time constant τ (s), > 0.
        time_constant_s: f64,
    },
}

/// The three gains (k1 1/s, k2 1/s², k3 1/s³) of the damped loop for τ and Schuler ω_s².
pub(crate) fn damping_gains(time_constant_s: f64, schuler2_per_s2: f64) -> (f64, f64, f64) {
    let inv = 1.0 / time_constant_s;
    (
        3.0 * inv,
        3.0 * inv * inv + 2.0 * schuler2_per_s2,
        inv * inv * inv,
    )
}
