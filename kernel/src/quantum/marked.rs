//! The marked set of a database: one bit per entry, in caller-lent words.
//!
//! The phase oracle of SPEC section 3 flips the sign of marked entries. Building the set
//! from a predicate evaluates it exactly once per entry and reports how many evaluations
//! that took: the simulator's `oracle_evaluations`, never mixed into `oracle_calls`.

use super::QaaError;

/// Words needed for `entries` bits.
pub const fn words_for(entries: usize) -> usize {
    entries.div_ceil(32)
}

/// A set of marked database entries over caller-lent storage.
#[derive(Debug)]
pub struct MarkedSet<'a> {
    words: &'a mut [u32],
    len: usize,
    count: usize,
}

impl<'a> MarkedSet<'a> {
    /// An empty set over `len` entries; `words` needs [`words_for`]`(len)` words
    /// ([`QaaError::BufferTooSmall`] otherwise).
    pub fn new(words: &'a mut [u32], len: usize) -> Result<Self, QaaError> {
        let need = words_for(len);
        let have = words.len();
        let words = words.get_mut(..need).ok_or(QaaError::BufferTooSmall { need, have })?;
        words.iter_mut().for_each(|w| *w = 0);
        Ok(MarkedSet { words, len, count: 0 })
    }

    /// Mark exactly the entries where `pred(i)` is true, calling it once per entry in
    /// order; returns the number of evaluations (`len`). A predicate error stops the build and
    /// is returned as it is.
    pub fn fill_from<F, E>(&mut self, mut pred: F) -> Result<u64, E>
    where
        F: FnMut(usize) -> Result<bool, E>,
    {
        self.words.iter_mut().for_each(|w| *w = 0);
        self.count = 0;
        for i in 0..self.len {
            if pred(i)? {
                self.mark(i);
            }
        }
        Ok(self.len as u64)
    }

    /// Mark entry `i` exactly when `pred` holds for the `i`-th item, calling it once per item
    /// in order, for the first `len` items; returns the number of evaluations. Entries past
    /// the items stay unmarked. A predicate error stops the build and is returned as it is.
    pub fn fill_zip<T, I, F, E>(&mut self, items: I, mut pred: F) -> Result<u64, E>
    where
        I: IntoIterator<Item = T>,
        F: FnMut(T) -> Result<bool, E>,
    {
        self.words.iter_mut().for_each(|w| *w = 0);
        self.count = 0;
        let mut evaluations = 0u64;
        for (i, item) in items.into_iter().take(self.len).enumerate() {
            evaluations += 1;
            if pred(item)? {
                self.mark(i);
            }
        }
        Ok(evaluations)
    }

    /// Mark entry `i` ([`QaaError::EntryOutside`] past the end).
    pub fn insert(&mut self, i: usize) -> Result<(), QaaError> {
        if i >= self.len {
            return Err(QaaError::EntryOutside);
        }
        self.mark(i);
        Ok(())
    }

    /// Mark entry `i < len` (a no-op past the words).
    #[inline]
    fn mark(&mut self, i: usize) {
        let Some(w) = self.words.get_mut(i / 32) else { return };
        let bit = 1u32 << (i % 32);
        if *w & bit == 0 {
            *w |= bit;
            self.count += 1;
        }
    }

    /// Whether entry `i` is marked (`false` past the end).
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        i < self.len && self.words.get(i / 32).is_some_and(|w| (w >> (i % 32)) & 1 == 1)
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the database has no entries.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of marked entries `m`.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The bit words (bit `i % 32` of word `i / 32` is entry `i`).
    pub fn words(&self) -> &[u32] {
        self.words
    }
}
