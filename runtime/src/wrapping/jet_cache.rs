//! The last few jets computed on this thread, by their arguments: a state's functions
//! (lengths, moment arms, forcing, Jacobian) ask for the same wrap in turn, often at a
//! higher order than before, and a lower order's entry still gives the plain run's
//! value.  A ring of a few entries, since only the current state's are reused.

use super::JET_PARTS;

/// Entries kept (the current state's wraps and a few before them).
const ENTRIES: usize = 8;

pub(super) struct JetCache<K> {
    entries: Vec<(K, u8, [f64; JET_PARTS])>,
    next: usize,
}

impl<K> Default for JetCache<K> {
    fn default() -> Self {
        JetCache {
            entries: Vec::new(),
            next: 0,
        }
    }
}

impl<K> JetCache<K> {
    /// A jet of at least `order` whose key is `same`.
    pub fn get(&self, same: impl Fn(&K) -> bool, order: u8) -> Option<[f64; JET_PARTS]> {
        self.entries
            .iter()
            .find(|(k, o, _)| *o >= order && same(k))
            .map(|e| e.2)
    }

    /// Any order's jet whose key is `same` (its value and flags are the plain run's).
    pub fn plain(&self, same: impl Fn(&K) -> bool) -> Option<[f64; JET_PARTS]> {
        self.entries.iter().find(|(k, _, _)| same(k)).map(|e| e.2)
    }

    /// Keeps `jet`, in place of the oldest entry once the ring is full.
    pub fn put(&mut self, key: K, order: u8, jet: [f64; JET_PARTS]) {
        let slot = self.next;
        self.next = (self.next + 1) % ENTRIES;
        if self.entries.len() < ENTRIES {
            self.entries.push((key, order, jet));
        } else {
            self.entries[slot] = (key, order, jet);
        }
    }
}
