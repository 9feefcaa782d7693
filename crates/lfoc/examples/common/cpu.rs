//! This thread's CPU time, for the benchmarks on a shared machine: the work done, whatever the
//! load. Read with `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, which the kernel brings up to date
//! on every call. `/proc/thread-self/schedstat`, read before, advances only at the scheduler's
//! tick (4 ms on this machine's kernel), so a median of operations shorter than that came out as
//! 0 or 4 ms, and longer ones carried up to 4 ms of error each.

/// Nanoseconds this thread has run; `None` where the clock is not available.
pub fn thread_cpu_ns() -> Option<u64> {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `clock_gettime` writes one `timespec` through the valid pointer it is given.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    (rc == 0).then(|| now.tv_sec as u64 * 1_000_000_000 + now.tv_nsec as u64)
}
