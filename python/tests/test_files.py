"""What the package reads and writes (docs/python.md, docs/inputs.md): its modules open no file
(the exports' text comes from the library, not from reading the written file back; files are
written and read through the io target, the CLI's), and the exports follow the CLI's rules: a
regular file written atomically, a character device or FIFO written through and never
replaced, anything else refused with one clear ValueError."""

from __future__ import annotations

import ast
import os
import pathlib
import stat
import threading

import pytest

import exoleg

PACKAGE = pathlib.Path(exoleg.__file__).resolve().parent


#: The drawing scripts installed beside the package (scripts/): the figures' one source, which
#: the CLI runs as programs. Their file access is the CLI's path (the tool's checked data file,
#: the identify figure's data); as modules of the package they are called with arrays.
SCRIPTS = ("animate_leg.py", "plot_identification.py")


def test_the_package_opens_no_file():
    """The package's own modules open no file, for reading or writing: every file goes through
    the io target (exoleg._core.write_file, produce_file, read_session_log,
    read_animation_run), so the CLI's rules hold for both faces (docs/inputs.md)."""
    modules = 0
    for source in sorted(PACKAGE.rglob("*.py")):
        text = source.read_text(encoding="utf-8")
        if source.name in SCRIPTS:
            if source.name == "animate_leg.py":
                # Only a regular file of exactly the expected size, opened without blocking.
                assert "O_NONBLOCK" in text and "S_ISREG" in text and "st_size != size" in text
            continue
        modules += 1
        tree = ast.parse(text)
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            f = node.func
            name = (f.id if isinstance(f, ast.Name)
                    else f.attr if isinstance(f, ast.Attribute) else "")
            where = f"{source.name}:{node.lineno}: {ast.unparse(node)}"
            assert name not in ("open", "fdopen", "read_text", "read_bytes", "write_text",
                                "write_bytes", "loadtxt", "genfromtxt", "fromfile", "mkstemp",
                                "mkdtemp", "TemporaryDirectory", "NamedTemporaryFile"), where
            if name == "savefig":  # a figure is drawn into memory, then written through io
                assert "BytesIO" in text and "png" in ast.unparse(node.args[0]), where
    assert modules >= 4  # _api, __init__, population's two: the scan sees the package


def test_export_to_a_path_returns_the_text_written_there(tmp_path):
    leg = exoleg.LegModel(1.9, 90)
    text = exoleg.export_urdf(leg)
    out = tmp_path / "leg.urdf"
    assert exoleg.export_urdf(leg, out) == text
    assert out.read_text(encoding="utf-8") == text
    assert [p.name for p in tmp_path.iterdir()] == ["leg.urdf"]  # no temporary file left


def test_export_to_a_device_or_fifo_writes_through_and_never_reads_back(tmp_path):
    leg = exoleg.LegModel(1.9, 90)
    text = exoleg.export_mjcf(leg)
    assert exoleg.export_mjcf(leg, "/dev/null") == text  # reading /dev/null back gave ""
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text(encoding="utf-8")))
    reader.start()
    assert exoleg.export_mjcf(leg, fifo) == text  # reading the FIFO back would wait forever
    reader.join(timeout=30)
    assert not reader.is_alive()
    assert got == [text]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # not replaced by a regular file


def test_export_over_a_directory_is_one_clear_error(tmp_path):
    leg = exoleg.LegModel(1.9, 90)
    target = tmp_path / "sub"
    target.mkdir()
    with pytest.raises(ValueError, match="is a directory") as e:
        exoleg.export_urdf(leg, target)
    assert "\n" not in str(e.value)
    assert target.is_dir()


def test_the_packages_own_writers_follow_the_same_rules(tmp_path):
    """ControlSession.to_csv and excite(output=...) write through the io target's writer (the
    CLI's, exoleg._core.write_file): a regular file whole, a device or FIFO written through and
    never replaced, a directory refused with one line, a link's target replaced and the link kept."""
    leg = exoleg.LegModel(1.75, 70)
    s = exoleg.control(leg, "pd-gravity", t_end=0.2)
    regular = tmp_path / "s.csv"
    s.to_csv(regular)
    text = regular.read_text()
    assert text.startswith("t,") and text.count("\n") == len(s.t) + 1
    s.to_csv("/dev/null")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()))
    reader.start()
    s.to_csv(fifo)
    reader.join(timeout=30)
    assert got == [text] and stat.S_ISFIFO(os.stat(fifo).st_mode)
    directory = tmp_path / "d"
    directory.mkdir()
    with pytest.raises(ValueError, match="is a directory, not a regular file") as e:
        s.to_csv(directory)
    assert "\n" not in str(e.value) and directory.is_dir()
    link = tmp_path / "link.csv"
    link.symlink_to(regular)
    regular.write_text("old\n")
    s.to_csv(link)
    assert link.is_symlink() and regular.read_text() == text
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "nowhere" / "x.csv")
    with pytest.raises(ValueError, match="dangling"):
        s.to_csv(dangling)
    # excite: the CSV of the library's samples, written through io; nothing is read back.
    ex = exoleg.excite(leg, duration=1, harmonics=1, output="/dev/null")
    assert len(ex) == 201 and ex.summary.endswith(", written to /dev/null")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "d", "dangling.csv", "link.csv", "pipe", "s.csv"
    ]  # no temporary file left
