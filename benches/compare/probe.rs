//! How busy this core is with work outside the program: the probe behind `compare_somrl
//! core-probe` (which compare.py reads before and after each online round) and behind the
//! fields `SOMRL_COMPARE_DEBUG=1` prints beside each `som-online` round.
//!
//! Why: on the project's VM an online round takes either about 3.8 us a step or about 6 us
//! (docs/benchmarks.md, "Why online rounds were bimodal"), and the slow rounds come with a
//! register-only loop running at half its rate on the same vCPU, unpreempted: the host has
//! put other work on the hyperthread beside it. Nothing in the guest sees that but such a
//! loop, so the harness measures one.

use std::time::Instant;

/// Integer additions per ns: six independent chains of register additions (no memory, no
/// constant operand, which this core's renamer would fold), 48 x 2^`log_iters` of them, timed.
/// A core running this thread alone issues about four and a half a cycle (14.6 a ns at 3.4
/// GHz here); a hyperthread of the same core busy with other work takes issue slots from it.
pub fn adds_per_ns(log_iters: u32) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        let iters: u64 = 1 << log_iters;
        let t = Instant::now();
        let (mut a, mut b, mut c, mut d, mut e, mut f) = (1u64, 2u64, 3u64, 4u64, 5u64, 6u64);
        let (k, mut n) = (std::hint::black_box(7u64), iters);
        // SAFETY: register arithmetic only.
        unsafe {
            std::arch::asm!(
                "2:",
                ".rept 8",
                "add {a}, {k}", "add {b}, {k}", "add {c}, {k}",
                "add {d}, {k}", "add {e}, {k}", "add {f}, {k}",
                ".endr",
                "dec {n}",
                "jnz 2b",
                a = inout(reg) a, b = inout(reg) b, c = inout(reg) c,
                d = inout(reg) d, e = inout(reg) e, f = inout(reg) f,
                k = in(reg) k, n = inout(reg) n,
                options(nomem, nostack),
            );
        }
        std::hint::black_box((a, b, c, d, e, f, n));
        (48 * iters) as f64 / t.elapsed().as_secs_f64() / 1e9
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = log_iters;
        f64::NAN
    }
}

/// What this core gives a thread now: the best of three 2 ms runs of [`adds_per_ns`] (what
/// `compare_somrl core-probe` prints, and what a gated round is bracketed by). The best, not
/// the slowest: the slowest of three read 12.0-14.4 around rounds of an unshared core, too
/// noisy to gate on, the best 14.0-14.6.
pub fn core_probe() -> f64 {
    (0..3).map(|_| adds_per_ns(19)).fold(0.0, f64::max)
}

/// Keeps this thread busy for `seconds` (what `compare_somrl spin` runs on the other vCPU in
/// benches/compare/bimodal.sh): `pause` instructions (a hyperthread beside it keeps nearly the
/// whole core), integer additions, or read-modify-write passes over a buffer of `kb` KB (with
/// `rmw`: 16 KB stays in L1, 1 MB in L2, 64 MB goes to memory). `None` for an unknown mode.
pub fn spin(mode: &str, seconds: f64, kb: usize) -> Option<u64> {
    let t = Instant::now();
    let mut buf = vec![1.0f32; kb.max(1) * 256];
    let mut work = 0u64;
    while t.elapsed().as_secs_f64() < seconds {
        match mode {
            "pause" => (0..1000).for_each(|_| std::hint::spin_loop()),
            "adds" => {
                std::hint::black_box(adds_per_ns(10));
            }
            "rmw" => buf
                .iter_mut()
                .for_each(|v| *v = std::hint::black_box(*v) + 1.0),
            _ => return None,
        }
        work += 1;
    }
    Some(work)
}

/// [`core_probe`] every 20 ms until it reads at least `gate` or 2 s have passed; its last
/// reading.
pub fn wait_for_core(gate: f64) -> f64 {
    let t = Instant::now();
    loop {
        let v = core_probe();
        if v >= gate || t.elapsed().as_secs_f64() > 2.0 {
            return v;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// The core clock in GHz: 8 x 2^22 dependent multiplications, three cycles each, timed. (The
/// AVX-512 frequency licence would show here; a busy hyperthread beside it hardly does.)
fn clock_ghz() -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        let iters: u64 = 1 << 22;
        let t = Instant::now();
        let (mut x, mut n) = (1u64, iters);
        // SAFETY: register arithmetic only.
        unsafe {
            std::arch::asm!(
                "2:",
                ".rept 8",
                "imul {x}, {x}",
                ".endr",
                "dec {n}",
                "jnz 2b",
                x = inout(reg) x,
                n = inout(reg) n,
                options(nomem, nostack),
            );
        }
        std::hint::black_box((x, n));
        (24 * iters) as f64 / t.elapsed().as_secs_f64() / 1e9
    }
    #[cfg(not(target_arch = "x86_64"))]
    f64::NAN
}

/// An address on this thread's stack (its offset in a page changes with ASLR and the size of
/// the environment).
pub fn stack_address() -> usize {
    let local = 0u8;
    std::hint::black_box(&local) as *const u8 as usize
}

/// The thread's CPU time in ns (CLOCK_THREAD_CPUTIME_ID, which unlike /proc's counters includes
/// the time since the last scheduler tick); 0 where it cannot be read.
fn thread_cpu_ns() -> u64 {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        #[repr(C)]
        struct Timespec {
            sec: i64,
            nsec: i64,
        }
        unsafe extern "C" {
            fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec { sec: 0, nsec: 0 };
        // SAFETY: `ts` is a timespec to write (its layout on 64-bit Linux).
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return (ts.sec as u64) * 1_000_000_000 + ts.nsec as u64;
        }
    }
    0
}

/// A field of a /proc file of `key: value` lines (0 if missing).
fn proc_field(text: &str, key: &str) -> u64 {
    text.lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.rsplit(':').next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(0)
}

/// The scheduler's counters of this thread and the machine (Linux; zeros elsewhere).
#[derive(Clone, Copy)]
struct Counters {
    cpu_ns: u64,
    /// Time runnable but waiting for a CPU (ns).
    wait_ns: u64,
    switches: u64,
    migrations: u64,
    /// The machine's steal time (USER_HZ ticks): the host running other work instead.
    steal: u64,
    /// Busy ticks (user, nice, system, irq, softirq) of CPUs 0 and 1.
    busy: [u64; 2],
    /// The CPU the thread last ran on.
    cpu: i64,
}

fn counters() -> Counters {
    let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
    let schedstat = read("/proc/thread-self/schedstat");
    let sched = read("/proc/thread-self/sched");
    let stat = read("/proc/stat");
    let me = read("/proc/thread-self/stat");
    let ticks = |line: Option<&str>| -> Vec<u64> {
        line.map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|t| t.parse().unwrap_or(0))
                .collect()
        })
        .unwrap_or_default()
    };
    let busy = |name: &str| {
        let v = ticks(stat.lines().find(|l| l.starts_with(name)));
        [0, 1, 2, 5, 6].iter().filter_map(|&i| v.get(i)).sum()
    };
    Counters {
        cpu_ns: thread_cpu_ns(),
        wait_ns: schedstat
            .split_whitespace()
            .nth(1)
            .and_then(|v| v.parse().ok())
            .unwrap_or(0),
        switches: proc_field(&sched, "nr_switches"),
        migrations: proc_field(&sched, "se.nr_migrations"),
        steal: ticks(stat.lines().next()).get(7).copied().unwrap_or(0),
        busy: [busy("cpu0 "), busy("cpu1 ")],
        // Field 39 (processor), counted after the command name's closing parenthesis.
        cpu: me
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(36))
            .and_then(|v| v.parse().ok())
            .unwrap_or(-1),
    }
}

/// The probes and counters at the start of a round.
pub struct Snapshot {
    ghz: f64,
    adds: f64,
    at: Counters,
}

impl Snapshot {
    /// Probes the core, then reads the counters.
    pub fn take() -> Self {
        let (ghz, adds) = (clock_ghz(), adds_per_ns(20));
        Self {
            ghz,
            adds,
            at: counters(),
        }
    }

    /// The JSON fields of the round since the snapshot, the core probed again after it.
    pub fn since(&self) -> String {
        let now = counters();
        let (ghz, adds) = (clock_ghz(), adds_per_ns(20));
        let (a, b) = (&self.at, &now);
        format!(
            "\"cpu_ns\": {}, \"wait_ns\": {}, \"switches\": {}, \"migrations\": {}, \
             \"steal_ticks\": {}, \"busy_ticks\": [{}, {}], \"cpu\": {}, \
             \"ghz_before\": {:.3}, \"ghz_after\": {ghz:.3}, \
             \"adds_per_ns_before\": {:.2}, \"adds_per_ns_after\": {adds:.2}",
            b.cpu_ns - a.cpu_ns,
            b.wait_ns - a.wait_ns,
            b.switches - a.switches,
            b.migrations - a.migrations,
            b.steal - a.steal,
            b.busy[0] - a.busy[0],
            b.busy[1] - a.busy[1],
            b.cpu,
            self.ghz,
            self.adds,
        )
    }
}
