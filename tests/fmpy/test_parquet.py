"""The master's Parquet outputs read by an independent reader (pyarrow): a run recorded to
.parquet holds the values of the same run recorded to CSV, bit for bit, with Boolean and Real
columns typed as such; a sweep's sweep.parquet holds the rows of its sweep.csv, with nulls
where a case failed."""
import csv
import pathlib
import subprocess

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_a_parquet_run_equals_the_csv_run(cosim_binary, ssp_dir, tmp_path):
    for ext in ("csv", "parquet"):
        subprocess.run([cosim_binary, "simulate", str(ssp_dir / "ifntsmc2.ssp"), "--stop", "1.0",
                        "--out", str(tmp_path / f"run.{ext}")], check=True, capture_output=True)
    header, rows = read_csv(tmp_path / "run.csv")
    table = pq.read_table(tmp_path / "run.parquet")
    assert table.column_names == header
    assert table.num_rows == len(rows) == 501
    assert table.schema.field("time").type == pa.float64()
    assert table.schema.field("plant.validity_warning").type == pa.bool_()
    for j, name in enumerate(header):
        col = table.column(name).to_numpy(zero_copy_only=False).astype(np.float64)
        text = np.array([float(r[j]) for r in rows])
        assert np.array_equal(col.view(np.uint64), text.view(np.uint64)), name


def test_sweep_parquet_holds_the_rows_of_sweep_csv(cosim_binary, ssp_dir, tmp_path):
    spec = tmp_path / "spec.toml"
    # the last grid value makes the controller refuse its gains: a failed case
    spec.write_text(f"""
system = "{ssp_dir / 'smc2.ssp'}"
stop = 1.0
samples = 2
[[grid]]
name = "controller.c1"
values = [1.5, 2.5, -1.0]
[[random]]
name = "controller.eps"
min = 0.005
max = 0.02
""")
    out = tmp_path / "sweep"
    subprocess.run([cosim_binary, "sweep", str(spec), "--out", str(out), "--jobs", "2"],
                   check=True, capture_output=True)
    header, rows = read_csv(out / "sweep.csv")
    table = pq.read_table(out / "sweep.parquet")
    assert table.column_names == header
    assert table.num_rows == len(rows) == 6
    assert table.schema.field("case").type == pa.int64()
    assert table.schema.field("error").type == pa.string()
    data = table.to_pylist()
    failed = 0
    for row, text in zip(data, rows):
        for name, cell in zip(header, text):
            value = row[name]
            if cell == "":
                assert value is None, (name, row)
            elif name == "error":
                assert value == cell
                failed += 1
            elif name == "left_validity":
                assert value == (cell != "0")
            else:
                assert float(value) == float(cell), (name, value, cell)
    assert failed == 2, "the two cases with c1 = -1 fail and name their error"
