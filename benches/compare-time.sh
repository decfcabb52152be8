#!/usr/bin/env bash
# Side-by-side benchmark of the time domain's W8 workload (benches/README.md): ridestudy
# against the scipy script a user would otherwise write (../shared/bench/scipy_quarter_car_time.py:
# solve_ivp RK45 at rtol 1e-6, one design at a time), same car, profile, speed and duration,
# in one run on the same machine; medians of RUNS runs. Also the half and full car's cost per
# simulated second, one thread against two, and peak RSS with and without histories.
#
# usage: benches/compare-time.sh [RUNS]     (BASELINE=path/to/scipy_quarter_car_time.py to override)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-3}
BASELINE=${BASELINE:-../shared/bench/scipy_quarter_car_time.py}
[ -f "$BASELINE" ] || { echo "no baseline at $BASELINE (set BASELINE=...)"; exit 2; }
python3 -m pip install --quiet --disable-pip-version-check numpy scipy
cargo build --release --quiet
BIN="${CARGO_TARGET_DIR:-target}/release/ridestudy"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# designs per second from the run's own clock ("N points computed in S s"), end to end with Parquet
rate() {
  "$BIN" run "$1" --out "$OUT" --force -q --threads "$2" \
    | sed -n 's/.*: \([0-9]*\) points computed in \([0-9.]*\) s.*/\1 \2/p' | awk '{printf "%.2f\n", $1 / $2}' | head -1
}
peak_rss() { /usr/bin/time -f %M "$BIN" run "$1" --out "$OUT" --force -q --threads 2 2>&1 >/dev/null | tail -1; }

python3 "$BASELINE" --write-profile "$OUT/w8-road.csv" 1000
cp benches/w8.toml benches/w8-half.toml benches/w8-full.toml "$OUT/"
sed -e 's/name = "w8"/name = "w8-history"/' "$OUT/w8.toml" >"$OUT/w8-history.toml"
printf 'history = { points = [0, 17, 34, 51, 68, 85, 102, 119, 136, 153, 170, 187, 204, 221, 238, 255] }\n' >>"$OUT/w8-history.toml"

# the baseline on 2 x 2 of the same dampers (about 2 s a design)
base=$(for _ in $(seq "$RUNS"); do python3 "$BASELINE" "$OUT/w8-road.csv" 2 2 10 20 | sed -n 's/.*designs_per_s=\([0-9.]*\).*/\1/p'; done | median)
w8_2=$(for _ in $(seq "$RUNS"); do rate "$OUT/w8.toml" 2; done | median)
w8_1=$(for _ in $(seq "$RUNS"); do rate "$OUT/w8.toml" 1; done | median)
half_2=$(for _ in $(seq "$RUNS"); do rate "$OUT/w8-half.toml" 2; done | median)
full_2=$(for _ in $(seq "$RUNS"); do rate "$OUT/w8-full.toml" 2; done | median)
rss_plain=$(peak_rss "$OUT/w8.toml")
rss_history=$(peak_rss "$OUT/w8-history.toml")

# one core's milliseconds per simulated second: 2 threads / (designs/s x 10 s)
per_second() { awk -v r="$1" 'BEGIN {printf "%.1f", 2 * 1000 / (r * 10)}'; }
echo
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); medians of $RUNS runs"
printf '%-52s %12s\n' "workload" "designs/s"
printf '%-52s %12s\n' "scipy baseline (solve_ivp RK45, 10 s at 20 m/s)" "$base"
printf '%-52s %12s\n' "W8 quarter car, certified, 2 threads" "$w8_2"
printf '%-52s %12s\n' "W8 quarter car, certified, 1 thread" "$w8_1"
printf '%-52s %12s\n' "W8 half car, certified, 2 threads" "$half_2"
printf '%-52s %12s\n' "W8 full car, certified, 2 threads" "$full_2"
echo
awk -v a="$w8_2" -v b="$base" 'BEGIN {printf "W8 / scipy: %.0f x (target 500 x)\n", a / b}'
awk -v a="$w8_2" -v b="$w8_1" 'BEGIN {printf "two threads / one: %.2f x\n", a / b}'
echo "one core's ms per simulated second: quarter $(per_second "$w8_2"), half $(per_second "$half_2"), full $(per_second "$full_2")"
echo "peak RSS: W8 ${rss_plain} KB, W8 with 16 histories ${rss_history} KB"
