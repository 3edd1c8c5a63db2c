"""Side-by-side timings of `toolkit resize` and `toolkit rotate` against their peers, in one run,
alternated round by round; the figure reported is the median over rounds of (ours / peer).

* ``resize``: the whole command (decode + resize + encode, wall time of a process), 4096x4096 RGB8
  PPM to 1024x1024 PPM with Lanczos 3: ``toolkit resize`` in linear light (its default) and with
  ``--colorspace srgb`` (what the peers do by default), against libvips ``vips resize IN OUT 0.25
  --kernel lanczos3`` (``VIPS_CONCURRENCY=T``), ImageMagick 6 ``convert IN -filter Lanczos -resize
  1024x1024 OUT`` (``MAGICK_THREAD_LIMIT=T``, a policy file lifting Debian's 256 MiB memory cap),
  and Pillow ``Image.resize((1024, 1024), LANCZOS)`` in a fresh ``python -c`` process
  (single-threaded by design). Ours runs with ``RAYON_NUM_THREADS=T``.
* ``rotate``: the in-memory kernel, 30 degrees on the 4096x4096 RGB8 image, canvas expanded:
  ``toolkit bench rotate`` (Lanczos 3 footprint, linear light; also Catmull-Rom, our default)
  against OpenCV ``cv2.warpAffine(img, M, size, flags=INTER_CUBIC)`` into a preallocated ``dst``,
  ``cv2.setNumThreads(T)``, timed in this process.

Setup (peers outside the repository; ../shared/docs/peers.md)::

    apt-get install -y imagemagick libvips-tools
    ~/peers/venv/bin/pip install numpy opencv-python-headless pillow scikit-image
    PEERS=~/peers ~/peers/venv/bin/python ../shared/tools/make_bench_images.py   # ~/peers/data/photo4k.ppm
    cargo build --release

Run (from the repository root)::

    ~/peers/venv/bin/python benches/peers/resample.py resize --image ~/peers/data/photo4k.ppm --threads 2 1
    ~/peers/venv/bin/python benches/peers/resample.py rotate --image ~/peers/data/photo4k.ppm --threads 2 1
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from peers import CONVERT, POLICY, toolkit_path  # benches/peers/peers.py, beside this script


def wall_ms(cmd, env):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return (time.perf_counter() - start) * 1e3


def run_resize(args, toolkit):
    tmp = Path(tempfile.mkdtemp())
    policy = tmp / "policy"
    policy.mkdir()
    (policy / "policy.xml").write_text(POLICY)
    src, out = args.image, str(tmp / "out.ppm")
    pillow = ("from PIL import Image; import sys; "
              "Image.open(sys.argv[1]).resize((1024, 1024), Image.LANCZOS).save(sys.argv[2])")
    sides = {
        "toolkit (linear)": lambda: [str(toolkit), "resize", src, out, "--size", "1024x1024",
                                     "--filter", "lanczos3"],
        "toolkit (srgb)": lambda: [str(toolkit), "resize", src, out, "--size", "1024x1024",
                                   "--filter", "lanczos3", "--colorspace", "srgb"],
        "vips": lambda: ["vips", "resize", src, out, "0.25", "--kernel", "lanczos3"],
        "imagemagick": lambda: [CONVERT, src, "-filter", "Lanczos", "-resize", "1024x1024", out],
        "pillow": lambda: [sys.executable, "-c", pillow, src, out],
    }
    results = {}
    for threads in args.threads:
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads), VIPS_CONCURRENCY=str(threads),
                   MAGICK_THREAD_LIMIT=str(threads), MAGICK_CONFIGURE_PATH=str(policy),
                   OMP_NUM_THREADS=str(threads))
        names = list(sides)
        samples = {n: [] for n in names}
        for r in range(args.rounds):
            order = names if r % 2 == 0 else names[::-1]
            for n in order:
                samples[n].append(wall_ms(sides[n](), env))
        row = {n: statistics.median(v) for n, v in samples.items()}
        ratios = {}
        for ours in ["toolkit (linear)", "toolkit (srgb)"]:
            for peer in ["vips", "imagemagick", "pillow"]:
                rs = [o / p for o, p in zip(samples[ours], samples[peer])]
                ratios[f"{ours} / {peer}"] = (statistics.median(rs), min(rs), max(rs))
        results[threads] = {"median_ms": row, "ratios": ratios}
        print(f"\nresize 4096->1024 lanczos3, whole command, {threads} thread(s), {args.rounds} rounds")
        for n, ms in row.items():
            print(f"  {n:18} {ms:9.1f} ms")
        for k, (m, lo, hi) in ratios.items():
            print(f"  {k:34} median ratio {m:.2f} (range {lo:.2f}-{hi:.2f})")
    return results


def run_rotate(args, toolkit):
    import cv2
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(args.image).convert("RGB"))
    h, w = img.shape[:2]
    a = math.radians(30.0)
    # The expanded canvas: the turned rectangle's bounding box, as ours makes it.
    ow = math.ceil(w * abs(math.cos(a)) + h * abs(math.sin(a)))
    oh = math.ceil(w * abs(math.sin(a)) + h * abs(math.cos(a)))
    m = cv2.getRotationMatrix2D((w / 2, h / 2), 30.0, 1.0)
    m[0, 2] += ow / 2 - w / 2
    m[1, 2] += oh / 2 - h / 2
    dst = np.empty((oh, ow, 3), np.uint8)

    def time_cv2(threads):
        cv2.setNumThreads(threads)
        times = []
        for i in range(args.repeat + 1):
            t = time.perf_counter()
            cv2.warpAffine(img, m, (ow, oh), dst=dst, flags=cv2.INTER_CUBIC)
            if i > 0:
                times.append((time.perf_counter() - t) * 1e3)
        return statistics.median(times)

    def time_ours(threads, filt):
        cmd = [str(toolkit), "bench", "rotate", args.image, "--degrees", "30", "--filter", filt,
               "--threads", str(threads), "--repeat", str(args.repeat), "--json"]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        return json.loads(out)["timing"]["median_ms"]

    results = {}
    for threads in args.threads:
        s = {"lanczos3": [], "catmull-rom": [], "cv2": []}
        for r in range(args.rounds):
            steps = [("lanczos3", lambda: time_ours(threads, "lanczos3")),
                     ("catmull-rom", lambda: time_ours(threads, "catmull-rom")),
                     ("cv2", lambda: time_cv2(threads))]
            for name, f in (steps if r % 2 == 0 else steps[::-1]):
                s[name].append(f())
        ratios = {}
        for ours in ["lanczos3", "catmull-rom"]:
            rs = [o / p for o, p in zip(s[ours], s["cv2"])]
            ratios[ours] = (statistics.median(rs), min(rs), max(rs))
        results[threads] = {k: statistics.median(v) for k, v in s.items()} | {"ratios": ratios}
        print(f"\nrotate 30 deg 4096x4096 RGB8 (in memory), {threads} thread(s), {args.rounds} rounds")
        for k in s:
            print(f"  {k:12} {statistics.median(s[k]):8.1f} ms")
        for k, (med, lo, hi) in ratios.items():
            print(f"  toolkit {k} / cv2 bicubic: median ratio {med:.2f} (range {lo:.2f}-{hi:.2f})")
    return results


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("job", choices=["resize", "rotate"])
    p.add_argument("--image", required=True)
    p.add_argument("--threads", type=int, nargs="+", default=[2])
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--toolkit")
    p.add_argument("--json")
    args = p.parse_args()
    toolkit = toolkit_path(args.toolkit)
    results = (run_resize if args.job == "resize" else run_rotate)(args, toolkit)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
