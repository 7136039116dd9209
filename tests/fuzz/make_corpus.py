#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<reader>/ (how the checked-in seeds were
made; rerun it to remake them). Every seed is written by the project or made here, small: no file of the
7-Scenes data is copied (its licence forbids that; scripts/fuzz.sh adds the shared frames' pose and split files
as extra seeds at run time when $SCR_TEST_DATA is set).

  tests/fuzz/make_corpus.py --scr BUILD/bin/scr [--out tests/fuzz/corpus]

`scr` must have LibTorch's commands (`scr train` writes model.json, train_state.json and checkpoint.json).
From `scr synth` (16x16 and 64x48 scenes): pose files, split files, scr_scene.json, colour and 16-bit depth
PNGs (the project's PNG writer); from `scr scene info --json`: the 7-Scenes default scene config; from a
3-step `scr train`: the model folder's JSON files and metrics.jsonl; from `scr scene info --cache`: coordinate
cache entries at 16x16. Made here: intrinsics files, the pose and split files in 7-Scenes' own layout
(tabs, CRLF, a byte order mark), bad inputs of tests/data/bad_input_test.cpp, PNGs in the layouts the project
does not write (palette, grey + alpha, 1-16 bit, Adam7 interlace, each row filter) and a baseline JPEG (libstb's
stbi_write_jpg, through ctypes)."""
import argparse
import ctypes
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def png(width, height, bit_depth, colour_type, rows, interlace=0, filters=None, extra=b""):
    """A PNG of `rows` (a list of per-row sample bytes, already packed), each row with its filter byte."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b""
    for y, row in enumerate(rows):
        f = filters[y % len(filters)] if filters else 0
        raw += bytes([f]) + row
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, interlace)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + chunk(b"IDAT", zlib.compress(raw, 9)) +
            chunk(b"IEND", b""))


def png_seeds(out):
    w, h = 8, 6
    grad = lambda x, y: (x * 31 + y * 17) & 0xFF
    write(f"{out}/grey8.png", png(w, h, 8, 0, [bytes(grad(x, y) for x in range(w)) for y in range(h)]))
    write(f"{out}/grey_alpha8.png",
          png(w, h, 8, 4, [bytes(v for x in range(w) for v in (grad(x, y), 255 - x)) for y in range(h)]))
    write(f"{out}/rgba8_filters.png",
          png(w, h, 8, 6, [bytes(v for x in range(w) for v in (grad(x, y), x * 9, y * 11, 200)) for y in range(h)],
              filters=[0, 1, 2, 3, 4, 1]))
    write(f"{out}/rgb16.png",
          png(w, h, 16, 2, [b"".join(struct.pack(">HHH", grad(x, y) * 257, x * 999, y * 777) for x in range(w))
                            for y in range(h)]))
    write(f"{out}/grey16_adam7.png",
          png(w, h, 16, 0, [b"".join(struct.pack(">H", (x + 1) * (y + 1) * 100) for x in range(w)) for y in range(h)],
              interlace=1))
    for bits in (1, 2, 4):
        per = 8 // bits
        rows = []
        for y in range(h):
            row = b""
            for x0 in range(0, w, per):
                v = 0
                for k in range(per):
                    v = (v << bits) | (((x0 + k) + y) % (1 << bits))
                row += bytes([v])
            rows.append(row)
        write(f"{out}/grey{bits}.png", png(w, h, bits, 0, rows))
    plte = bytes(v for i in range(4) for v in (i * 60, 255 - i * 60, 128))
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    write(f"{out}/palette_trns.png",
          png(w, h, 8, 3, [bytes((x + y) % 4 for x in range(w)) for y in range(h)],
              extra=chunk(b"PLTE", plte) + chunk(b"tRNS", bytes([255, 128, 0]))))


def jpeg_seed(path):
    lib = ctypes.CDLL("libstb.so.0")
    w, h = 16, 8
    pixels = bytes(v for y in range(h) for x in range(w) for v in ((x * 16) & 255, (y * 32) & 255, 128))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if not lib.stbi_write_jpg(path.encode(), w, h, 3, pixels, 50):
        sys.exit(f"stbi_write_jpg failed for {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scr", required=True, help="the scr binary (with LibTorch's commands)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus"))
    a = ap.parse_args()
    out = a.out
    tmp = tempfile.mkdtemp(prefix="scr-corpus-")
    try:
        run = lambda *args: subprocess.run([a.scr, *args], check=True, stdout=subprocess.DEVNULL)
        s16, s64, model = f"{tmp}/s16", f"{tmp}/s64", f"{tmp}/model"
        run("synth", "--preset", "stairs", "--seed", "5", "--resolution", "16x16", "--train-sequences", "2",
            "--train-frames", "2", "--test-sequences", "1", "--test-frames", "1", "--threads", "1", "--out", s16)
        run("synth", "--preset", "room", "--seed", "3", "--resolution", "64x48", "--train-sequences", "1",
            "--train-frames", "4", "--test-sequences", "1", "--test-frames", "2", "--threads", "1", "--out", s64)
        run("scene", "info", s16, "--no-cache", "--sample", "1", "--json", f"{tmp}/info.json")
        run("scene", "info", s16, "--cache", f"{tmp}/cache", "--sample", "2")  # coordinate cache entries at 16x16
        run("train", "--scene", s64, "--out", model, "--preset", "cpu", "--steps", "3", "--checkpoint-every", "2",
            "--validation-frames", "1", "--device", "cpu", "--threads", "1", "--replicas", "1", "--workers", "1")
        read = lambda p: open(p, "rb").read()

        # Pose files: the project's, the same in 7-Scenes' layout, and bad ones.
        pose = read(f"{s16}/seq-01/frame-000000.pose.txt")
        write(f"{out}/pose/scr-synth.pose.txt", pose)
        write(f"{out}/pose/scr-synth-2.pose.txt", read(f"{s64}/seq-01/frame-000003.pose.txt"))
        seven = b"\r\n".join(b" \t".join(f"{float(x):.7e}".encode() for x in line.split()) + b" \t"
                             for line in pose.strip().split(b"\n")) + b"\r\n"
        write(f"{out}/pose/7scenes-layout.pose.txt", seven)
        write(f"{out}/pose/bom.pose.txt", b"\xef\xbb\xbf" + pose)
        for name, text in {"comma": "1,0,0,0\n0,1,0,0\n0,0,1,0\n0,0,0,1\n",
                           "translation-1e300": "1 0 0 0\n0 1 0 1e300\n0 0 1 0\n0 0 0 1\n",
                           "nan": "1 0 0 0\n0 1 0 0\n0 0 1 nan\n0 0 0 1\n",
                           "truncated": "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n",
                           "not-rotation": "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}.items():
            write(f"{out}/pose/bad-{name}.pose.txt", text)

        # Split files.
        write(f"{out}/split/scr-synth-TrainSplit.txt", read(f"{s16}/TrainSplit.txt"))
        write(f"{out}/split/scr-synth-TestSplit.txt", read(f"{s16}/TestSplit.txt"))
        write(f"{out}/split/7scenes-layout-TrainSplit.txt", b"sequence1\r\nsequence2\r\nsequence4\r\n")
        write(f"{out}/split/bom-comments-blank.txt", b"\xef\xbb\xbf# training\n\nsequence12 # end\n  sequence3\t\n")
        write(f"{out}/split/bad-seq1.txt", b"seq1\n")
        write(f"{out}/split/bad-empty.txt", b"# nothing\n")

        # Scene configs: the synthetic renderer's, the 7-Scenes defaults (scr scene info), and variants.
        config = json.loads(read(f"{s16}/scr_scene.json"))
        write(f"{out}/scene_config/scr-synth.scr_scene.json", read(f"{s16}/scr_scene.json"))
        write(f"{out}/scene_config/7scenes-defaults.json", json.dumps(json.load(open(f"{tmp}/info.json"))["config"]))
        write(f"{out}/scene_config/color-only.json",
              json.dumps({"registration": "none", "color": {"width": 64, "height": 48, "fx": 52.5, "fy": 52.5}}))
        write(f"{out}/scene_config/calibrated-depth-only.json",
              json.dumps({"registration": "calibrated", "depth": config["depth"], "depth_unit_m": 0.0001,
                          "color_extension": ".color.jpg"}))
        write(f"{out}/scene_config/bad-width-fraction.json", json.dumps({"color": {"width": 640.9}}))
        write(f"{out}/scene_config/bad-last-row.json",
              json.dumps({"color_from_depth": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 5, 1]]}))

        # model.json: the training's, and variants of its "model" section.
        mj = json.loads(read(f"{model}/model.json"))
        write(f"{out}/model_json/scr-train.model.json", read(f"{model}/model.json"))
        write(f"{out}/model_json/minimal.json", json.dumps({"model": mj["model"]}))
        old = dict(mj["model"])
        old.pop("levels")
        write(f"{out}/model_json/no-levels-bf16-init.json",
              json.dumps({"model": old, "precision": "bf16", "init_model": "/models/base"}))
        write(f"{out}/model_json/bad-no-model.json", json.dumps({"format": "scr-model-1"}))
        write(f"{out}/model_json/bad-centre.json", json.dumps({"model": {"centre": [1, 2]}}))

        # The checkpoint set's JSON files.
        write(f"{out}/train_state/scr-train.train_state.json", read(f"{model}/train_state.json"))
        write(f"{out}/train_state/scr-train.checkpoint.json", read(f"{model}/checkpoint.json"))
        write(f"{out}/train_state/minimal.json", json.dumps({"step": 7, "total_steps": 9}))
        write(f"{out}/train_state/bad-step.json", json.dumps({"step": -1}))

        # Intrinsics files (the project reads them, writes none): 7-Scenes' colour camera, one with text after
        # the numbers, bad ones.
        write(f"{out}/intrinsics/scr-7scenes.intrinsics.txt", "525 525 320 240\n")
        write(f"{out}/intrinsics/scr-12scenes-like.intrinsics.txt", "572.0\t572.0\t320.0\t240.0\r\nlens: kinect\n")
        write(f"{out}/intrinsics/bad-three-numbers.txt", "525 525 320\n")
        write(f"{out}/intrinsics/bad-inf-focal.txt", "inf 525 320 240\n")

        # Coordinate cache entries (compact, 16x16): the project's, one cut short, one of another magic.
        entries = sorted(os.path.join(d, f) for d, _, fs in os.walk(f"{tmp}/cache") for f in fs if f.endswith(".bin"))
        for i, e in enumerate(entries[:2]):
            write(f"{out}/coord_cache/scr-16x16-{i}.bin", read(e))
        write(f"{out}/coord_cache/bad-cut.bin", read(entries[0])[:-1])
        write(f"{out}/coord_cache/bad-magic.bin", b"SCRX" + read(entries[0])[4:])

        # metrics.jsonl: the training's, and one a kill left (a row cut short, rows after the checkpoint).
        metrics = read(f"{model}/metrics.jsonl")
        write(f"{out}/metrics/scr-train.metrics.jsonl", metrics)
        write(f"{out}/metrics/killed.metrics.jsonl", metrics + b'{"step":150,"loss":0.5}\n\n{"step":99,"lo')

        # Images: the project's PNG writer (colour, 16-bit depth), other PNG layouts, one JPEG.
        for scene, tag in ((s16, "16x16"), (s64, "64x48")):
            write(f"{out}/image/scr-{tag}.color.png", read(f"{scene}/seq-01/frame-000000.color.png"))
            write(f"{out}/image/scr-{tag}.depth.png", read(f"{scene}/seq-01/frame-000000.depth.png"))
        png_seeds(f"{out}/image")
        jpeg_seed(f"{out}/image/stb-16x8.jpg")
    finally:
        shutil.rmtree(tmp)
    total = sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(out) for f in fs)
    count = sum(len(fs) for _, _, fs in os.walk(out))
    print(f"make_corpus.py: {count} seeds, {total} bytes in {out}")


if __name__ == "__main__":
    main()
