"""benchmarks/newton_trace.py: the neighbour count that tells BCC from close packing,
and a tiny run of the script end to end."""

import numpy as np

from benchmarks import newton_trace as nt
from micro import packing as pk

D = 2.0e-5


def test_neighbour_histogram_counts_8_in_bcc_and_12_in_fcc():
    for lattice, z in (("bcc", 8), ("fcc", 12)):
        h = nt.neighbour_histogram(pk.lattice(lattice, 3, D), 1.08, D)
        assert h[z] == 1.0 and np.sum(h) == 1.0


def test_the_script_logs_every_iteration(tmp_path, capsys):
    log = tmp_path / "t.jsonl"
    assert nt.main(["--size", "54", "--max-iter", "50", "--log", str(log)]) == 0
    out = capsys.readouterr().out
    n_iter = int(out.split("\n")[1].split()[0])
    lines = [line for line in log.read_text().splitlines() if '"iteration"' in line
             and '"event": "iteration"' in line]
    assert n_iter > 0 and len(lines) == n_iter
    assert "neighbours within 1.08 D at the start: {8: 1.0}" in out
