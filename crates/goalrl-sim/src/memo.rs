//! A small process-wide memo for set-up work that is a pure function of its inputs and asked for
//! again and again in one run: the broad phase's grid of an arena (`broad`), the event bounds of
//! a robot (`goalrl::goals::generate::EventBounds::measure`).
//!
//! **Why this shape.** Such a memo holds a handful of entries (one per arena or robot of a run),
//! so a short list searched in order is all it needs: no hashing, and a key only has to compare
//! equal, which lets a caller key by the exact bits of its inputs. At most `capacity` entries are
//! kept, the oldest dropped first, so that a long-lived process (a Python session, a Ray worker)
//! cannot grow it without bound. The value is computed outside the lock, so threads that ask for
//! different keys do not wait for each other; two threads that ask for the same new key may both
//! compute it, and the value is the same either way.

use std::sync::{Mutex, MutexGuard, PoisonError};

/// Values by key, at most `capacity` of them (see the module docs). `const`-constructible, for a
/// `static`.
#[derive(Debug)]
pub struct Memo<K, V> {
    entries: Mutex<Vec<(K, V)>>,
    capacity: usize,
}

impl<K: PartialEq, V: Clone> Memo<K, V> {
    /// An empty memo that keeps at most `capacity` values (at least one).
    pub const fn new(capacity: usize) -> Self {
        Memo {
            entries: Mutex::new(Vec::new()),
            capacity: if capacity == 0 { 1 } else { capacity },
        }
    }

    /// The value kept for `key`, or `make()`'s, kept for next time; an error of `make` is
    /// returned and nothing is kept.
    pub fn get_or_try<E>(&self, key: K, make: impl FnOnce() -> Result<V, E>) -> Result<V, E> {
        if let Some((_, v)) = self.lock().iter().find(|(k, _)| *k == key) {
            return Ok(v.clone());
        }
        let v = make()?;
        let mut entries = self.lock();
        if !entries.iter().any(|(k, _)| *k == key) {
            if entries.len() == self.capacity {
                entries.remove(0);
            }
            entries.push((key, v.clone()));
        }
        Ok(v)
    }

    /// [`Memo::get_or_try`] for a `make` that cannot fail.
    pub fn get_or_make(&self, key: K, make: impl FnOnce() -> V) -> V {
        match self.get_or_try(key, || Ok::<V, std::convert::Infallible>(make())) {
            Ok(v) => v,
            Err(never) => match never {},
        }
    }

    /// Values kept now.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether nothing is kept.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The entries; a panic elsewhere while the lock was held leaves them whole (each push is
    /// one complete entry), so a poisoned lock is used as it is.
    fn lock(&self) -> MutexGuard<'_, Vec<(K, V)>> {
        self.entries.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

// The tests of this module: tests/integration/memo.rs.
