//! Items made on one thread, worked on by several, and taken in the order they were made: the
//! shape of `gangway solve`, whose rows are read in batches, solved and formatted on as many
//! threads as there are cores, and written in order.
//!
//! Item k goes to worker k mod N and its result is taken from that worker: each worker takes
//! its items in order and hands its results back in order, so taking them round robin is the
//! order they were made in, with no reordering. Each hand-over holds at most a few items, so
//! memory stays flat in the number of items.

use std::num::NonZeroUsize;
use std::ops::ControlFlow;
use std::sync::mpsc::sync_channel;

/// Items waiting for a worker, and results waiting to be taken, per worker.
const WAITING: usize = 2;

/// Runs `make` on a thread of its own, which hands each item it makes to the function it is
/// given (`false` back when nothing takes items any more: it should stop); `work` on `workers`
/// threads, each item's result; and `take` on the calling thread, on the results in the order
/// their items were made, until it breaks. Returns what `take` broke with, or `None` when every
/// item's result was taken.
///
/// When `take` breaks, the workers stop at their next result and `make` is told at its next
/// item, and this returns when every thread has. A thread that panics panics this; a thread
/// the system cannot start is an error, and nothing is made.
pub fn in_order<I: Send, O: Send, B>(
    workers: NonZeroUsize,
    make: impl FnOnce(&mut dyn FnMut(I) -> bool) + Send,
    work: impl Fn(I) -> O + Sync,
    mut take: impl FnMut(O) -> ControlFlow<B>,
) -> std::io::Result<Option<B>> {
    let count = workers.get();
    std::thread::scope(|scope| {
        let work = &work;
        let (mut to_workers, mut from_workers) = (Vec::with_capacity(count), Vec::with_capacity(count));
        for _ in 0..count {
            let (to_worker, items) = sync_channel::<I>(WAITING);
            let (result, from_worker) = sync_channel::<O>(WAITING);
            // Started, the workers before a failed start end when their hand-overs close.
            std::thread::Builder::new().spawn_scoped(scope, move || {
                for item in items {
                    if result.send(work(item)).is_err() {
                        return; // nothing takes results any more
                    }
                }
            })?;
            to_workers.push(to_worker);
            from_workers.push(from_worker);
        }
        std::thread::Builder::new().spawn_scoped(scope, move || {
            let mut next = 0;
            make(&mut |item| {
                let taken = to_workers[next % count].send(item).is_ok();
                next += 1;
                taken
            });
            // The hand-overs close here: each worker ends after its last item.
        })?;
        // A worker's results end when it has ended: after the last item made, in turn.
        for k in 0.. {
            let Ok(result) = from_workers[k % count].recv() else { return Ok(None) };
            if let ControlFlow::Break(value) = take(result) {
                return Ok(Some(value));
            }
        }
        unreachable!("the loop over every count returns")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn workers(n: usize) -> NonZeroUsize {
        NonZeroUsize::new(n).expect("a positive count")
    }

    #[test]
    fn results_come_in_the_order_items_were_made_whatever_the_workers_take() {
        for count in [1, 2, 3, 7] {
            let mut taken = Vec::new();
            let ended = in_order(
                workers(count),
                |hand| {
                    for k in 0..500u64 {
                        assert!(hand(k), "every item is taken");
                    }
                },
                // Uneven work: some items take far longer, so workers finish out of turn.
                |k| {
                    if k % 13 == 0 {
                        std::thread::sleep(std::time::Duration::from_micros(200));
                    }
                    k * k
                },
                |result| {
                    taken.push(result);
                    ControlFlow::<()>::Continue(())
                },
            )
            .unwrap();
            assert_eq!(ended, None);
            assert_eq!(taken, (0..500u64).map(|k| k * k).collect::<Vec<_>>(), "{count} workers");
        }
    }

    #[test]
    fn a_break_stops_the_making_and_the_work_and_is_returned() {
        for count in [1, 2, 4] {
            let made = std::sync::atomic::AtomicU64::new(0);
            let ended = in_order(
                workers(count),
                |hand| {
                    // Endless unless told to stop.
                    for k in 0u64.. {
                        made.store(k, std::sync::atomic::Ordering::Relaxed);
                        if !hand(k) {
                            return;
                        }
                    }
                },
                |k| k,
                |k| if k == 10 { ControlFlow::Break("ten") } else { ControlFlow::Continue(()) },
            )
            .unwrap();
            assert_eq!(ended, Some("ten"));
            // Made beyond the eleven taken by at most what each worker holds (its items waiting,
            // the one it works on, its results waiting and the one it hands back), and the one
            // refused.
            let ahead = made.load(std::sync::atomic::Ordering::Relaxed);
            assert!(ahead <= 11 + (2 * WAITING as u64 + 2) * count as u64, "{ahead} made with {count} workers");
        }
    }

    #[test]
    fn nothing_made_is_nothing_taken() {
        let ended = in_order(workers(3), |_hand| {}, |k: u32| k, |_| ControlFlow::Break(())).unwrap();
        assert_eq!(ended, None);
    }

    #[test]
    fn a_worker_that_panics_panics_the_caller_rather_than_ending_the_results_early() {
        let outcome = std::panic::catch_unwind(|| {
            let mut taken = 0;
            let _ = in_order(
                workers(2),
                |hand| {
                    for k in 0..100u32 {
                        if !hand(k) {
                            return;
                        }
                    }
                },
                |k| {
                    assert!(k != 37, "item 37 cannot be worked on");
                    k
                },
                |_| {
                    taken += 1;
                    ControlFlow::<()>::Continue(())
                },
            );
            taken
        });
        assert!(outcome.is_err(), "the panic reaches the caller: {outcome:?}");
    }
}
