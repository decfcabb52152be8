#!/usr/bin/env bash
# Behaviour unchanged across a refactor: runs the shipped studies with two ridestudy
# binaries and compares what they write: `check`'s output (`run`'s, with its timings, is not compared), every Parquet table's contents
# (read back with pyarrow: a footer holds timestamps, so the files' bytes differ) and every
# plot's bytes.
#
#   tests/golden/compare.sh BEFORE_BINARY AFTER_BINARY [STUDY.toml ...]
#
# Without studies: those of studies/ that use the `layout` input or sweep a damper curve,
# and the inerter map. Exits non-zero at the first difference.
set -euo pipefail
before=$1
after=$2
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
if [ $# -eq 0 ]; then
    set -- $(grep -l 'layout\|damper' "$root"/studies/*.toml | sort) \
        "$root/studies/optimum-comfort.toml" "$root/studies/inerter-map.toml"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for study in $(printf '%s\n' "$@" | sort -u); do
    name=$(basename "$study" .toml)
    for side in before after; do
        bin=$before
        [ "$side" = after ] && bin=$after
        mkdir -p "$work/$side"
        # the study's path is echoed: run both from the same place
        (cd "$root" && "$bin" check "$study") >"$work/$side/$name.check" 2>&1 || true
        (cd "$root" && "$bin" run "$study" --out "$work/$side/out" --yes --quiet) >"$work/$side/$name.run" 2>&1 || true
    done
    if ! diff -u "$work/before/$name.check" "$work/after/$name.check"; then
        echo "DIFFERENT check output: $name"
        status=1
    fi
done
python3 - "$work/before/out" "$work/after/out" <<'PY' || status=1
import math, os, sys
import pyarrow.parquet as pq

before, after = sys.argv[1], sys.argv[2]

def same(tb, ta):
    # NaN is a value of the tables (an input not given, an output not computed): equal to NaN
    if tb.schema.remove_metadata() != ta.schema.remove_metadata():
        return False
    nan = lambda v: "NaN" if isinstance(v, float) and math.isnan(v) else v
    return all([nan(v) for v in tb[n].to_pylist()] == [nan(v) for v in ta[n].to_pylist()] for n in tb.column_names)

def files(top):
    return sorted(os.path.relpath(os.path.join(d, f), top) for d, _, fs in os.walk(top) for f in fs)

b, a = files(before), files(after)
bad = 0
for f in sorted(set(b) ^ set(a)):
    print(f"only in {'before' if f in b else 'after'}: {f}")
    bad += 1
compared = {"parquet": 0, "png": 0}
for f in sorted(set(b) & set(a)):
    pb, pa = os.path.join(before, f), os.path.join(after, f)
    if f.endswith(".parquet"):
        tb, ta = pq.read_table(pb), pq.read_table(pa)
        if not same(tb, ta):
            print(f"DIFFERENT table: {f}")
            bad += 1
        compared["parquet"] += 1
    elif f.endswith(".png"):
        if open(pb, "rb").read() != open(pa, "rb").read():
            print(f"DIFFERENT plot: {f}")
            bad += 1
        compared["png"] += 1
print(f"compared {compared['parquet']} tables and {compared['png']} plots: {bad} differences")
sys.exit(1 if bad or not compared["parquet"] else 0)
PY
exit $status
