//! The one error type of the library. Every message is one line that names what was wrong
//! (which key, which value) and what was expected.

use thiserror::Error;

/// What went wrong. `Display` gives a one-line message fit for `error: …` on a terminal.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A key could not be used: `index` is 0-based, `coords` is the key as given, `reason`
    /// continues the sentence ("is not a unit quaternion: …").
    #[error("key {index} ({coords}) {reason}")]
    Key {
        index: usize,
        coords: String,
        reason: String,
    },
    /// Two keys that no curve of the requested kind can join.
    #[error("keys {first} and {second} {reason}")]
    KeyPair {
        first: usize,
        second: usize,
        reason: String,
    },
    /// An operation of an algebra that is undefined for its argument (inverse of a lightlike
    /// split quaternion, log of −1, …).
    #[error("{0}")]
    Algebra(String),
    /// The chapter-4 projection method found no chart, or its curve left the chart.
    #[error("{0}")]
    Chart(String),
    /// A request that is malformed as a whole (too few keys, zero samples, too large …).
    #[error("{0}")]
    Request(String),
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;
