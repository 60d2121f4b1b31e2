"""Bad paths and bad files end `rve` with one line naming the path, exit 2, never a
traceback (issue 16): --out a folder or under a plain file, --plots a file, a law file
that is not a law, a packing file that is not a packing, a full disk."""

import errno

import pytest

from coupling.cli import main
from tests.coupling.test_cli_fit import write_curve


def one_line_error(capsys, rc, *names):
    err = capsys.readouterr().err.strip()
    assert rc == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    for name in names:
        assert name in err, err
    return err


@pytest.fixture
def paths(tmp_path):
    curve = tmp_path / "curve.csv"
    write_curve(curve)
    folder = tmp_path / "folder"
    folder.mkdir()
    plain = tmp_path / "plain"
    plain.write_text("not a folder\n")
    return curve, folder, plain


FIT = ["fit", "{curve}", "--kind", "chebyshev", "--order", "8"]


@pytest.mark.parametrize("argv,shown", [
    (FIT + ["--out", "{folder}"], "{folder}"),
    (FIT + ["--out", "{plain}/law.json"], "{plain}"),
    (FIT + ["--out", "{folder}/law.json", "--plot", "{plain}/fit.png"], "{plain}"),
    (["compress", "bcc", "--cells", "1", "--steps", "2", "--out", "{folder}"], "{folder}"),
    (["compress", "bcc", "--cells", "1", "--steps", "2", "--out", "{plain}/c.csv"],
     "{plain}"),
    (["impact", "--out", "{folder}"], "{folder}"),
    (["impact", "--out", "{plain}/run.h5"], "{plain}"),
    (["impact", "--out", "{folder}/run.h5", "--plots", "{plain}"], "{plain}"),
    (["hugoniot", "--out", "{plain}"], "{plain}"),
    (["hugoniot", "--out", "{plain}/h"], "{plain}"),
    (["compare", "--laws", "ch", "--velocities", "52", "--out", "{plain}"], "{plain}"),
    (["sweep", "--grid", "velocity=52", "--out", "{plain}"], "{plain}"),
    (["paper", "--quick", "--out", "{plain}"], "{plain}"),
])
def test_bad_output_path_is_one_line_naming_it(paths, capsys, argv, shown):
    curve, folder, plain = paths
    fill = {"curve": curve, "folder": folder, "plain": plain}
    rc = main([a.format(**fill) for a in argv])
    one_line_error(capsys, rc, shown.format(**fill))


def test_full_disk_while_writing_the_law_is_one_line_naming_the_file(paths, capsys,
                                                                      monkeypatch):
    from coupling import laws

    curve, folder, _ = paths
    out = folder / "law.json"

    def full(self, path):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(laws.RVELaw, "save", full)
    rc = main(["fit", str(curve), "--kind", "chebyshev", "--order", "8", "--out", str(out)])
    one_line_error(capsys, rc, str(out), "No space left on device")


@pytest.mark.parametrize("text,said", [
    ("[1, 2, 3]\n", "JSON list"),
    ("a law, really\n", "not JSON"),
    ('{"format": "%s", "params": [1.0]}\n', "kind: missing"),
    ('{"format": "%s", "kind": null, "params": [1.0]}\n', "kind = None"),
    ('{"format": "%s", "kind": 1, "params": "abc"}\n', "params = 'abc'"),
])
def test_a_law_file_that_is_not_a_law_is_one_line_naming_it(tmp_path, capsys, text, said):
    from coupling.laws import LAW_FILE_FORMAT

    law = tmp_path / "law.json"
    law.write_text(text.replace("%s", LAW_FILE_FORMAT))
    rc = main(["impact", "--rve", str(law), "--out", str(tmp_path / "run.h5")])
    one_line_error(capsys, rc, str(law), said)


def test_a_binary_law_file_is_one_line_naming_it(tmp_path, capsys):
    law = tmp_path / "law.json"
    law.write_bytes(b"\xff\xfe\x00\x81")
    rc = main(["impact", "--rve", str(law), "--out", str(tmp_path / "run.h5")])
    one_line_error(capsys, rc, str(law))


@pytest.mark.parametrize("text", [
    "hello world\n",
    '3\nLattice="1 0 0 0 1 0 0 0 1" Properties=species:S:1:pos:R:3:radius:R:1 pbc="T T T"\n'
    "H 0 0 0 0.1\nH 0.5 0.5 0.5 0.1\n",  # says 3 atoms, holds 2
])
def test_a_packing_file_that_is_not_a_packing_is_one_line_naming_it(tmp_path, capsys, text):
    pk = tmp_path / "p.extxyz"
    pk.write_text(text)
    rc = main(["compress", str(pk), "--steps", "2", "--out", str(tmp_path / "c.csv")])
    one_line_error(capsys, rc, str(pk))


def test_a_failed_law_write_keeps_the_previous_law_file(paths, monkeypatch):
    from coupling import laws

    curve, folder, _ = paths
    out = folder / "law.json"
    assert main(["fit", str(curve), "--kind", "chebyshev", "--order", "8",
                 "--out", str(out)]) == 0
    before = out.read_bytes()

    def broken(self):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(laws.RVELaw, "to_json", broken)
    assert main(["fit", str(curve), "--kind", "chebyshev", "--order", "6",
                 "--out", str(out)]) == 2
    assert out.read_bytes() == before
    assert [p.name for p in folder.iterdir()] == ["law.json"]
