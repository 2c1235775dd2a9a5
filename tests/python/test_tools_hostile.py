"""The tools facing a hostile disk and hostile files: a full disk in every
output format (one line in errno's words, no partial file, in mipwarp-rectify,
mipwarp-plane and mipwarp-batch, which names the job's error, not a lost
worker), and a decompression bomb (a PNG whose header claims 50000x50000,
refused from the header before any pixel is decoded)."""

import json
import os
import struct
import zlib

import numpy as np
import pytest

from mipwarp.tools import _io
from test_tools_faults import in_mount_namespace, run_tool

#: The output formats the tools write, where this OpenImageIO has a writer.
FORMATS = [ext for ext in ("png", "jpg", "tif", "exr", "webp") if _io.oiio.ImageOutput.create(f"x.{ext}")]

IDENTITY = ["--corners", "-0.5,-0.5,127.5,-0.5,127.5,127.5,-0.5,127.5", "--size", "128x128"]

# $1 python, $2 the disk, $3 the input, $4 the formats, $5 the file of stderr lines, $6 the batch's job list.
# A tmpfs of two pages, one taken: no format packs 128x128 noise into the page left.
FULL_DISK = """
mount -t tmpfs -o size=8k none "$2"
head -c 7000 /dev/zero > "$2/fill"
set +e
for ext in $4; do
  "$1" -m mipwarp.tools.rectify "$3" "$2/out.$ext" %s 2>>"$5"; echo "$ext $?"
done
"$1" -m mipwarp.tools.plane "$3" "$2/plane.jpg" --size 128x80 2>>"$5"; echo "plane $?"
"$1" -m mipwarp.tools.batch --list "$6" --jobs 1 --quiet 2>>"$5"; echo "batch $?"
ls -a "$2"
""" % " ".join(IDENTITY)


def test_a_full_disk_fails_every_format_in_one_line_and_leaves_nothing(tmp_path):
    noise = np.random.default_rng(11).integers(0, 256, (128, 128, 3), dtype=np.uint8)
    source = str(tmp_path / "in.png")
    _io.write_image(source, noise)
    disk, errors = tmp_path / "disk", tmp_path / "errors"
    disk.mkdir()
    jobs = tmp_path / "jobs.json"
    jobs.write_text(json.dumps([{"input": source, "output": str(disk / "batch.jpg"),
                                 "homography": [1, 0, 0, 0, 1, 0, 0, 0, 1]}]))
    r = in_mount_namespace(FULL_DISK, disk, source, " ".join(FORMATS), errors, jobs)
    codes = "".join(f"{ext} 1\n" for ext in FORMATS) + "plane 1\n0 written, 1 failed, from 1 sources\nbatch 1\n"
    assert r.stdout == codes + ".\n..\nfill\n", r.stdout + r.stderr  # no output, no temporary
    lines = errors.read_text().splitlines()
    full = "No space left on device"
    assert lines[:len(FORMATS) + 1] == [f"mipwarp-rectify: error: cannot write '{disk}/out.{ext}': {full}"
                                        for ext in FORMATS] + [
                                            f"mipwarp-plane: error: cannot write '{disk}/plane.jpg': {full}"]
    batch_job = f"{disk}/batch.jpg"
    assert lines[len(FORMATS) + 1:] == [f"mipwarp-batch: failed: {batch_job}: cannot write '{batch_job}': {full}",
                                        f"mipwarp-batch: 1 jobs failed, of the inputs {source}; once they are fixed, "
                                        "the same command with --resume runs them alone"]


def bomb(path, width=50000, height=50000):
    """A one-bit grey PNG of no pixel data whose IHDR (its CRC fixed) claims width x height, padded with a
    private chunk to 300 KB: OpenImageIO 3's own guard refuses a header claiming some 10^4 times the file's size
    (and Debian's 2.4 none), as the 304 KB bomb of issue 32 passed it."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    header = struct.pack(">IIBBBBB", width, height, 1, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"paDd", bytes(300_000))
                     + chunk(b"IDAT", zlib.compress(b"\0\0")) + chunk(b"IEND", b""))
    return str(path)


def refusal(path, limit=268435456):  # _io.MAX_PIXELS, 2^28
    return (f"cannot read '{path}': its header says 50000x50000, 2500000000 pixels, over the limit of {limit} that "
            "guards against decompression bombs: give --max-pixels to raise it")


@pytest.mark.parametrize("module, args", [("rectify", ["--corners", "1,1,30,2,29,20,2,21"]), ("plane", [])])
def test_a_decompression_bomb_is_refused_from_its_header(tmp_path, module, args):
    path = bomb(tmp_path / "bomb.png")
    r = run_tool(module, [path, str(tmp_path / "out.png")] + args)
    assert (r.returncode, r.stderr) == (1, f"mipwarp-{module}: error: {refusal(path)}\n")
    r = run_tool(module, [path, str(tmp_path / "out.png"), "--max-pixels", "2499999999"] + args)
    assert r.stderr == f"mipwarp-{module}: error: {refusal(path, 2499999999)}\n"
    assert sorted(os.listdir(tmp_path)) == ["bomb.png"]


def test_at_the_limit_a_header_is_believed_and_the_decoder_has_its_say(tmp_path):
    path = bomb(tmp_path / "bomb.png", 2000, 2000)
    r = run_tool("rectify", [path, str(tmp_path / "out.png"), "--corners", "1,1,30,2,29,20,2,21",
                             "--max-pixels", "4000000"])
    assert r.returncode == 1 and "decompression" not in r.stderr and f"cannot read '{path}': " in r.stderr, r.stderr


def test_batch_names_the_bomb_in_the_same_words(tmp_path):
    path = bomb(tmp_path / "bomb.png")
    out = tmp_path / "out"
    out.mkdir()
    r = run_tool("batch", [path, "--homography", "1,0,0,0,1,0,0,0,1", "--outdir", str(out), "--quiet"])
    assert r.returncode == 1
    assert r.stderr.splitlines()[0] == f"mipwarp-batch: failed: {out}/bomb.png: {refusal(path)}"
    assert os.listdir(out) == []


def test_the_limit_is_a_whole_number(tmp_path):
    r = run_tool("rectify", ["in.png", "out.png", "--corners", "1,1,30,2,29,20,2,21", "--max-pixels", "1e9"])
    assert r.returncode == 1 and "'1e9' is not a count of pixels: give a whole number, 0 for no limit" in r.stderr


@pytest.mark.parametrize("ext", [e for e in ("j2k", "jp2") if _io.oiio.ImageOutput.create(f"x.{e}")])
def test_a_writer_that_picks_its_codec_by_the_name_writes_the_temporary_itself(tmp_path, ext):
    # JPEG 2000's writer encodes nothing to a file in memory, whose /proc path has no extension.
    image = np.random.default_rng(3).integers(0, 256, (64, 96, 3), dtype=np.uint8)
    assert _io.write_image(str(tmp_path / f"out.{ext}"), image) == "uint8"
    assert _io.read_image(str(tmp_path / f"out.{ext}"))[0].shape == image.shape
