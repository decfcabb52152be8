#!/usr/bin/env python3
"""The output folders are read by polars, pandas, pyarrow and DuckDB: run a small study with the
ridestudy binary and read it back with each, checking the row count, the columns, the units
and a value against the errata (the Fig. 10.7 car on B = 1e-6, u = 20 m/s: RMS body
acceleration 0.944459 m/s^2 over the full band).

usage: check_readers.py PATH/TO/ridestudy
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import duckdb
import pandas as pd
import polars as pl
import pyarrow.parquet as pq

STUDY = """
name = "readers"
model = "quarter_car"
description = "read back by polars, pandas, pyarrow and DuckDB"
[fixed]
m_s = 1000.0
m_n = 100.0
k = 70000.0
p = 560000.0
[axes]
c_copt = { linspace = [0.5, 2.0, 7] }
b = [0.0, 20.0, 40.0]
[road]
B = 1e-6
u = 20.0
band = "full"
"""


def main() -> int:
    binary = Path(sys.argv[1]).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "readers.toml").write_text(STUDY)
        subprocess.run([str(binary), "run", "readers.toml", "-q"], cwd=tmp, check=True, stdout=subprocess.DEVNULL)
        results = Path(tmp) / "outputs" / "readers" / "results"
        df = pl.read_parquet(str(results / "*.parquet")).sort("point")
        pdf = pd.read_parquet(results).sort_values("point")
        for name, frame_rows, columns in (("polars", df.height, df.columns), ("pandas", len(pdf), list(pdf.columns))):
            assert frame_rows == 21, f"{name}: {frame_rows} rows"
            for col in ("point", "status", "m_s", "c", "b", "c_copt", "rms_body_acc", "rms_body_acc_wk", "dlc", "comfort"):
                assert col in columns, f"{name}: no column {col}"
        row = df.filter((pl.col("c_copt") == 1.0) & (pl.col("b") == 0.0))
        assert row.height == 1, row
        value = row["rms_body_acc"][0]
        assert abs(value / 0.944459 - 1) < 1e-6, f"polars: rms_body_acc = {value}"
        pvalue = pdf[(pdf.c_copt == 1.0) & (pdf.b == 0.0)]["rms_body_acc"].iloc[0]
        assert pvalue == value, (pvalue, value)
        assert (df["status"] == "ok").all()
        part = pq.ParquetFile(next(results.glob("*.parquet")))
        assert part.schema_arrow.field("rms_body_acc").metadata[b"unit"] == b"m/s^2"
        assert b'name = "readers"' in part.metadata.metadata[b"ridestudy.study"]
        # pyarrow (and so pandas) read the schema's metadata from the Arrow schema, not the footer
        table_meta = pq.read_table(next(results.glob("*.parquet"))).schema.metadata or {}
        for key in (b"ridestudy.study", b"ridestudy.study_hash", b"ridestudy.model", b"ridestudy.version", b"ridestudy.method"):
            assert key in table_meta, f"pyarrow: no {key!r} in the schema metadata: {list(table_meta)}"
        assert b'name = "readers"' in table_meta[b"ridestudy.study"]
        assert table_meta[b"ridestudy.study_hash"] == part.metadata.metadata[b"ridestudy.study_hash"]
        # every reader sees the units in the footer's key `ridestudy.units` (column -> unit, JSON)
        first = next(results.glob("*.parquet"))
        polars_units = json.loads(pl.read_parquet_metadata(first)["ridestudy.units"])
        rows = duckdb.sql(f"select value from parquet_kv_metadata('{first}') where key = 'ridestudy.units'").fetchall()
        assert len(rows) == 1, f"duckdb: ridestudy.units appears {len(rows)} times"
        text = rows[0][0]
        duckdb_units = json.loads(text.decode() if isinstance(text, bytes) else text)
        for name, units in (("polars", polars_units), ("duckdb", duckdb_units)):
            assert set(units) == set(df.columns), f"{name}: ridestudy.units covers {sorted(units)}, not {df.columns}"
            for col in df.columns:
                expected = part.schema_arrow.field(col).metadata[b"unit"].decode()
                assert units[col] == expected, f"{name}: {col} in {units[col]!r}, the field says {expected!r}"
            assert units["rms_body_acc"] == "m/s^2" and units["c"] == "N s/m" and units["point"] == "", units
        count = duckdb.sql(f"select count(*) from read_parquet('{results}/*.parquet')").fetchall()[0][0]
        assert count == 21, f"duckdb: {count} rows"
        print(f"polars {pl.__version__}, pandas {pd.__version__}, duckdb {duckdb.__version__}: 21 rows, units (ridestudy.units too) and rms_body_acc = {value:.6f} m/s^2 read back")
    return 0


if __name__ == "__main__":
    sys.exit(main())
