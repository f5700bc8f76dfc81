#!/usr/bin/env bash
# The experiments behind docs/benchmarks.md, "Why online rounds were bimodal": online rounds
# pinned to cpu0 under SCHED_FIFO (no preemption by the machine's other work) with the
# harness's probes of the core (SOMRL_COMPARE_DEBUG=1), (1) alone, (2) with cpu1 held by a
# SCHED_FIFO pause loop or left to other work, alternating, (3) beside co-runners on cpu1, and
# (4) a minute's trace of the probe. Needs root (chrt) and 2 CPUs; writes to OUT_DIR; takes
# about two minutes (holding one or both CPUs at real-time priority for part of the first).
#
#   benches/compare/bimodal.sh OUT_DIR [ROUNDS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:?usage: bimodal.sh OUT_DIR [ROUNDS]}"; n="${2:-20}"
mkdir -p "$out"
cargo build --profile release-lto --locked -q -p somrl-benches --bin compare_somrl --manifest-path "$root/Cargo.toml"
bin="$(cargo metadata --format-version 1 --no-deps --manifest-path "$root/Cargo.toml" | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')/release-lto/compare_somrl"
"$bin" write-data "$out/data" >/dev/null
rounds() { # TAG: 3 pinned real-time rounds, each line tagged
  SOMRL_COMPARE_DEBUG=1 chrt -f 50 taskset -c 0 "$bin" som-online "$out/data" 10000 3 2>&1 >/dev/null \
    | sed "s/^{/{\"tag\": \"$1\", /"
}
for i in $(seq "$n"); do rounds alone >> "$out/alone.jsonl"; sleep 0.3; done
# The pauses keep each CPU's real-time share under the kernel's throttling limit (95% of each
# second), which would otherwise stop a round for 50 ms.
for i in $(seq "$n"); do
  rounds free >> "$out/held_or_free.jsonl"; sleep 0.3
  chrt -f 50 taskset -c 1 "$bin" spin pause 0.6 >/dev/null & sleep 0.02
  rounds held >> "$out/held_or_free.jsonl"; wait; sleep 0.3
done
for i in 1 2 3; do
  for co in "pause 0" "adds 0" "rmw 16" "rmw 1024" "rmw 65536"; do
    set -- $co
    chrt -f 50 taskset -c 1 "$bin" spin "$1" 1.0 "$2" >/dev/null & sleep 0.05
    rounds "$1-$2" >> "$out/co_runners.jsonl"; wait; sleep 0.3
  done
done
# (4) A trace: the core probe on cpu0 about every 270 ms for a minute, with the machine's steal
# ticks and the sectors written to disk, to set the probe against what the guest sees.
for i in $(seq 240); do
  echo "$(chrt -f 50 taskset -c 0 "$bin" core-probe | tr -dc '0-9.') $(awk '/^cpu /{print $9}' /proc/stat) $(awk '{w+=$10} END{print w}' /proc/diskstats)"
  sleep 0.25
done > "$out/trace.txt"
python3 - "$out" <<'PY'
import json, statistics, sys
d = sys.argv[1]
rows = [list(map(float, l.split())) for l in open(f"{d}/trace.txt") if len(l.split()) == 3]
p = [r[0] for r in rows]
print(f"trace: {len(p)} probes, {min(p):.1f} to {max(p):.1f} additions a ns, median {statistics.median(p):.1f}")
steps = [(b[0], b[1] - a[1], (b[2] - a[2]) * 512 / 1e6) for a, b in zip(rows, rows[1:])]
for name, g in (("unshared (>= 13.9)", [x for x in steps if x[0] >= 13.9]), ("shared (< 12)", [x for x in steps if x[0] < 12])):
    if g:
        print(f"  {name}: {len(g)} probes; steal {statistics.mean(x[1] for x in g):.2f} ticks, "
              f"{statistics.mean(x[2] for x in g):.2f} MB written, on average since the probe before")
for f in ("alone", "held_or_free", "co_runners"):
    rows = [json.loads(l) for l in open(f"{d}/{f}.jsonl")]
    for tag in dict.fromkeys(r["tag"] for r in rows):
        rs = [r for r in rows if r["tag"] == tag]
        us = [r["step_s"] * 1e6 for r in rs]
        slow = [r for r in rs if r["step_s"] > 5e-6]
        fast = [r for r in rs if r["step_s"] < 4.6e-6]
        probe = lambda g: statistics.median(min(r["adds_per_ns_before"], r["adds_per_ns_after"]) for r in g) if g else float("nan")
        print(f"{f:13s} {tag:10s} rounds {len(rs):3d}  step median {statistics.median(us):.2f} us, "
              f"{len(slow)} above 5 us; core probe {probe(fast):.1f} adds/ns around rounds below 4.6 us, "
              f"{probe(slow):.1f} around those above 5 us; switches {max(r['switches'] for r in rs)} at most")
    offs = {}
    for r in rows:
        offs.setdefault((r["round"], r["codebook"] % 4096), []).append(r["step_s"] > 5e-6)
    print(f"{'':13s} codebook offset mod 4096 by round: " + ", ".join(f"round {k[0]} at {k[1]}: {sum(v)} of {len(v)} slow" for k, v in sorted(offs.items())))
PY
