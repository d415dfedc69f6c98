//! Buffers handed back for reuse between threads, so a stream of batches does not allocate
//! and free a batch's worth of memory each time.
//!
//! Measured on `gangway solve` of 10⁶ rows, where each batch of 1024 rows holds half a
//! megabyte of text several times over: freed on one thread after being filled on another,
//! the allocator gave the memory back to the system and took it again for the next batch, a
//! quarter of a million page faults and a tenth of the run's time.

use std::sync::Mutex;

/// Spare values of one kind, taken and given back by any thread.
#[derive(Debug, Default)]
pub(super) struct Spares<T> {
    spare: Mutex<Vec<T>>,
}

impl<T> Spares<T> {
    pub fn new() -> Spares<T> {
        Spares { spare: Mutex::new(Vec::new()) }
    }

    /// A spare value, or a new one from `new` when there is none.
    pub fn take(&self, new: impl FnOnce() -> T) -> T {
        self.spare.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).pop().unwrap_or_else(new)
    }

    /// `value` kept for a later [`Spares::take`].
    pub fn give(&self, value: T) {
        self.spare.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).push(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_given_back_is_taken_again_before_a_new_one_is_made() {
        let spares = Spares::new();
        let first: Vec<u8> = spares.take(|| Vec::with_capacity(64));
        let pointer = first.as_ptr();
        spares.give(first);
        let again = spares.take(|| panic!("a spare was given back"));
        assert_eq!(again.as_ptr(), pointer, "the same buffer");
        assert_eq!(spares.take(|| vec![1u8]), [1], "none left: a new one");
    }
}
