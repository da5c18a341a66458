//! The quantum layer: amplitude amplification on a simulated register (SPEC section 3, paper
//! section II), quantum counting (Algorithm 1 line 5) and BBHT search.
//!
//! * [`StateVector`]: `2^n` `Complex<f32>` amplitudes in caller-lent storage, the fused Grover
//!   iterate and Born-rule measurement;
//! * [`MarkedSet`]: the phase oracle's marked entries, one bit each;
//! * [`TwoAmplitude`]: the exact two-number model of a phase-oracle Grover run;
//! * [`counting`]: quantum counting by exact sampling of the phase-estimation distribution;
//! * [`bbht`]: Boyer-Brassard-Hoyer-Tapp search for an unknown number of marked entries.

pub mod bbht;
pub mod counting;
mod marked;
mod state;
mod two_amplitude;

pub use marked::{words_for, MarkedSet};
pub use state::{Amp, BornSampler, StateVector, MAX_QUBITS};
pub use two_amplitude::TwoAmplitude;

use crate::rng::RngError;
use core::fmt;

/// Every way a quantum-simulation operation can fail.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum QaaError {
    /// More qubits than the simulator accepts.
    TooManyQubits {
        /// Qubits asked for.
        qubits: u32,
        /// [`MAX_QUBITS`].
        max: u32,
    },
    /// A caller-lent buffer is too short.
    BufferTooSmall {
        /// Entries needed.
        need: usize,
        /// Entries lent.
        have: usize,
    },
    /// The marked set and the register have different sizes.
    SizeMismatch {
        /// Amplitudes in the register.
        state: usize,
        /// Entries in the marked set.
        marked: usize,
    },
    /// An entry index past the end of the database.
    EntryOutside,
    /// Measurement of a state whose norm is zero (or NaN).
    ZeroState,
    /// A database of zero entries, or more marked entries than entries.
    BadCount,
    /// Quantum counting with a precision outside `1..=max` bits.
    PrecisionOutOfRange {
        /// Bits asked for.
        bits: u32,
        /// [`counting::MAX_PRECISION`].
        max: u32,
    },
    /// The random generator failed.
    Rng(RngError),
}

impl From<RngError> for QaaError {
    fn from(e: RngError) -> Self {
        QaaError::Rng(e)
    }
}

impl fmt::Display for QaaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            QaaError::TooManyQubits { qubits, max } => {
                write!(f, "{qubits} qubits is over the simulator's limit of {max}")
            }
            QaaError::BufferTooSmall { need, have } => {
                write!(f, "buffer too small: {need} entries needed, {have} lent")
            }
            QaaError::SizeMismatch { state, marked } => {
                write!(f, "marked set of {marked} entries for a register of {state} amplitudes")
            }
            QaaError::EntryOutside => f.write_str("database entry outside the register"),
            QaaError::ZeroState => f.write_str("cannot measure a state of norm zero"),
            QaaError::BadCount => {
                f.write_str("need a non-empty database and at most as many marked entries as entries")
            }
            QaaError::PrecisionOutOfRange { bits, max } => {
                write!(f, "quantum counting needs 1 to {max} precision bits, got {bits}")
            }
            QaaError::Rng(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for QaaError {}
