#!/usr/bin/env bash
# Side-by-side benchmark of the W1 workload (benches/README.md): ridestudy against the numpy
# baseline a user would otherwise write, in one run on the same machine; medians of RUNS runs.
# W1 runs with the certified default (every RMS within 1e-8), beside the fixed 512-point grid
# it replaced (w1-grid) and a lightly damped variant (w1-light, c/c_opt from 0.01). Also W2
# (exact full band), W3 (pitch plane), W4 (half car), W5 (constrained optimisations), W6 (W1's
# box as a 2^20-point Sobol' sample), W7 (the full car on two tracks), one
# thread against two, and peak RSS at 1/16 and full size.
#
# usage: benches/compare.sh [RUNS]     (BASELINE=path/to/numpy_quarter_car_sweep.py to override)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
BASELINE=${BASELINE:-../shared/bench/numpy_quarter_car_sweep.py}
[ -f "$BASELINE" ] || { echo "no baseline at $BASELINE (set BASELINE=...)"; exit 2; }
python3 -m pip install --quiet --disable-pip-version-check numpy pyarrow
cargo build --release --quiet
BIN="${CARGO_TARGET_DIR:-target}/release/ridestudy"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

# ridestudy's rate as printed in its summary ("(N points/s, ...)"), end to end with Parquet.
rate() { "$BIN" run "$1" --out "$OUT" --force -q --threads "$2" | sed -n 's/.*(\([0-9]*\) points\/s.*/\1/p' | head -1; }
peak_rss() { /usr/bin/time -f %M "$BIN" run "$1" --out "$OUT" --force -q --threads 2 2>&1 >/dev/null | tail -1; }

# The baseline on a subset of the same grid (16^4 = 65 536 designs); its figure counts compute only.
base=$(for _ in $(seq "$RUNS"); do python3 "$BASELINE" 16 16 16 16 512 "$OUT/base.parquet" | sed -n 's/.*designs_per_s=\([0-9]*\).*/\1/p'; done | median)
w1_2=$(for _ in $(seq "$RUNS"); do rate benches/w1.toml 2; done | median)
w1g_2=$(for _ in $(seq "$RUNS"); do rate benches/w1-grid.toml 2; done | median)
w1l_2=$(for _ in $(seq "$RUNS"); do rate benches/w1-light.toml 2; done | median)
w1_1=$(for _ in $(seq "$RUNS"); do rate benches/w1.toml 1; done | median)
w2_2=$(for _ in $(seq "$RUNS"); do rate benches/w2.toml 2; done | median)
w3_2=$(for _ in $(seq "$RUNS"); do rate benches/w3.toml 2; done | median)
w4_2=$(for _ in $(seq 3); do rate benches/w4.toml 2; done | median)
# W7: the full car on isotropic two-track roads
w7_2=$(for _ in $(seq 3); do rate benches/w7.toml 2; done | median)
# W6: W1's box as a 2^20-point scrambled Sobol' sample
w6_2=$(for _ in $(seq "$RUNS"); do rate benches/w6.toml 2; done | median)
# W5: optimisations ("points") per second, and the mean evaluations per optimum
w5_2=$(for _ in $(seq "$RUNS"); do rate benches/w5.toml 2; done | median)
w5_1=$(for _ in $(seq "$RUNS"); do rate benches/w5.toml 1; done | median)
w5_evals=$(python3 -c "import pyarrow.parquet as pq; print(round(pq.read_table('$OUT/w5/results').column('evaluations').to_pandas().mean()))")
sed -e 's/name = "w1"/name = "w1-sixteenth"/' -e 's/mn_ms = { linspace = \[0.05, 0.2, 32\] }/mn_ms = { linspace = [0.05, 0.2, 8] }/' \
    -e 's/p_k = { linspace = \[2.0, 12.0, 32\] }/p_k = { linspace = [2.0, 12.0, 8] }/' benches/w1.toml >"$OUT/w1-sixteenth.toml"
rss_small=$(peak_rss "$OUT/w1-sixteenth.toml")
rss_full=$(peak_rss benches/w1.toml)

echo
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); medians of $RUNS runs"
printf '%-44s %14s\n' "workload" "points/s"
printf '%-44s %14s\n' "numpy baseline, W1 grid subset (compute only)" "$base"
printf '%-44s %14s\n' "W1 certified, 2 threads (Parquet written)" "$w1_2"
printf '%-44s %14s\n' "W1 fixed 512-point grid, 2 threads" "$w1g_2"
printf '%-44s %14s\n' "W1 lightly damped, certified, 2 threads" "$w1l_2"
printf '%-44s %14s\n' "W1 certified, 1 thread" "$w1_1"
printf '%-44s %14s\n' "W2 exact (closed form), 2 threads" "$w2_2"
printf '%-44s %14s\n' "W3 pitch plane, 2 threads" "$w3_2"
printf '%-44s %14s\n' "W4 half car with delay, 2 threads" "$w4_2"
printf '%-44s %14s\n' "W7 full car, isotropic tracks, 2 threads" "$w7_2"
printf '%-44s %14s\n' "W6 Sobol' sample of W1's box, 2 threads" "$w6_2"
printf '%-44s %14s\n' "W5 constrained optima, 2 threads (optima/s)" "$w5_2"
printf '%-44s %14s\n' "W5 constrained optima, 1 thread (optima/s)" "$w5_1"
echo "W5: $w5_evals evaluations per optimum on average"
awk -v a="$w6_2" -v b="$w1_2" 'BEGIN {printf "W6 / W1: %.2fx (target 1x: a sample costs what a grid does)\n", a / b}'
awk -v a="$w1_2" -v b="$base" 'BEGIN {printf "W1 / baseline: %.0fx (target 100x)\n", a / b}'
awk -v a="$w1_2" -v b="$w1g_2" 'BEGIN {printf "W1 certified / W1 fixed grid with its estimate: %.2fx\n", a / b}'
awk -v a="$w2_2" -v b="$w1_2" 'BEGIN {printf "W2 / W1: %.2fx (target 3x)\n", a / b}'
awk -v a="$w1_2" -v b="$w1_1" 'BEGIN {printf "W1, 2 threads / 1 thread: %.2fx (target 1.8x)\n", a / b}'
awk -v s="$rss_small" -v f="$rss_full" 'BEGIN {printf "W1 peak RSS: %.0f MiB at 1/16 size, %.0f MiB at full size (target < 300 MiB)\n", s / 1024, f / 1024}'
# 26 floating-point operations per point and frequency (benches/README.md), 512 frequencies
awk -v a="$w1g_2" 'BEGIN {printf "W1 fixed-grid floating-point rate: %.1f GFLOP/s (26 flops x 513 frequencies per point, plus the coarse rule)\n", a * 26 * 513 * 1.5 / 1e9}'
