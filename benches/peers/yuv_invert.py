"""Side-by-side timings of `toolkit yuv-invert` against its peers, measured in one run, alternated.

Two comparisons (BENCHMARKS.md records the results):

* ``kernel``: the in-memory kernel, no I/O. Ours is timed by ``toolkit bench yuv-invert`` (a
  subprocess, which reports the median of its own repeats); OpenCV's ``cv2.transform`` with the
  same 3x4 matrix (A | 255*bias) is timed in this process, ``cv2.setNumThreads(T)``, writing into
  a preallocated ``dst`` (its fastest form; the allocating call is timed too). Same image, same
  thread count, the order of the two sides swapped every round; the figure reported is the median
  over rounds of (ours / peer).
* ``command``: the whole command, decode + invert + encode, as wall time of a subprocess:
  ``toolkit yuv-invert IN OUT`` against ImageMagick 6 ``convert IN -color-matrix M OUT`` with the
  equivalent 6x6 matrix (offsets normalised in the 6th column), ``RAYON_NUM_THREADS=T`` against
  ``MAGICK_THREAD_LIMIT=T``, and a policy file (``MAGICK_CONFIGURE_PATH``) lifting Debian's 256 MiB
  memory cap so the 4096x4096 image is not pushed to a disk cache. Before timing, ImageMagick's
  output is compared with ours (it must agree within one level).

The matrix is computed from ``toolkit yuv-matrices --json`` (the lecture pair):
``A = M^-1 diag(0, -1, -1) M`` and ``bias = M^-1 (0.5, 0, 0)``, so ``out = A rgb + bias``.

Setup (peers live outside the repository; see ../shared/docs/peers.md)::

    apt-get install -y imagemagick hyperfine
    python3 -m venv ~/peers/venv && ~/peers/venv/bin/pip install numpy opencv-python-headless pillow scikit-image
    PEERS=~/peers ~/peers/venv/bin/python ../shared/tools/make_bench_images.py   # ~/peers/data/photo4k.{png,ppm}
    cargo build --release

Run (from the repository root)::

    ~/peers/venv/bin/python benches/peers/yuv_invert.py kernel --image ~/peers/data/photo4k.ppm --threads 1 2
    ~/peers/venv/bin/python benches/peers/yuv_invert.py command --image ~/peers/data/photo4k.ppm --threads 1 2
    ~/peers/venv/bin/python benches/peers/yuv_invert.py command --image ~/peers/data/photo4k.png --threads 2

Add ``--json FILE`` to keep every sample. The machine is shared and noisy: that is why both sides
are measured in the same run, alternated, and only the median ratio is reported.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from peers import CONVERT, POLICY, toolkit_path  # benches/peers/peers.py, beside this script


def lecture_affine(toolkit):
    """A (3x3) and bias (3) of the default inversion, from the toolkit's own matrices."""
    out = subprocess.run([str(toolkit), "yuv-matrices", "--json"], check=True, capture_output=True, text=True)
    pair = next(m for m in json.loads(out.stdout) if m["name"] == "lecture")
    forward, inverse = np.array(pair["forward"]), np.array(pair["inverse"])
    a = inverse @ np.diag([0.0, -1.0, -1.0]) @ forward
    bias = inverse @ np.array([0.5, 0.0, 0.0])
    return a, bias


def color_matrix_arg(a, bias):
    """ImageMagick 6's 6x6 -color-matrix (R G B K A offset), offsets normalised to [0, 1]."""
    m = np.eye(6)
    m[:3, :3] = a
    m[:3, 5] = bias
    return " ".join(f"{v:.9g}" for v in m.ravel())


def read_rgb(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


def ratio_summary(ours, peer):
    ratios = [o / p for o, p in zip(ours, peer)]
    return {
        "ours_median_ms": statistics.median(ours),
        "peer_median_ms": statistics.median(peer),
        "median_ratio": statistics.median(ratios),
        "ratio_min": min(ratios),
        "ratio_max": max(ratios),
        "rounds": len(ratios),
    }


def run_kernel(args, toolkit):
    import cv2

    a, bias = lecture_affine(toolkit)
    img = read_rgb(args.image)
    h, w = img.shape[:2]
    m = np.hstack([a, 255.0 * bias[:, None]]).astype(np.float32)
    dst = np.empty_like(img)

    # Agreement first: cv2 rounds a float result; ours is exact. Report how far apart they are.
    ref = cv2.transform(img, m)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "ours.ppm"
        subprocess.run([str(toolkit), "yuv-invert", args.image, str(out)], check=True)
        ours = read_rgb(out)
    diff = np.abs(ours.astype(np.int16) - ref.astype(np.int16))
    agreement = {"max_abs_diff": int(diff.max()), "samples_differing": float((diff > 0).mean())}
    print(f"cv2.transform vs toolkit output: max |diff| {agreement['max_abs_diff']} level(s), "
          f"{100 * agreement['samples_differing']:.4f}% of samples differ")

    def time_cv2(threads, use_dst):
        cv2.setNumThreads(threads)
        samples = []
        for i in range(args.warmup + args.repeat):
            t = time.perf_counter()
            if use_dst:
                cv2.transform(img, m, dst=dst)
            else:
                cv2.transform(img, m)
            if i >= args.warmup:
                samples.append((time.perf_counter() - t) * 1e3)
        return statistics.median(samples)

    def time_ours(threads):
        cmd = [str(toolkit), "bench", "yuv-invert", args.image, "--threads", str(threads),
               "--repeat", str(args.repeat), "--warmup", str(args.warmup), "--json"]
        return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["median_ms"]

    results = {}
    for threads in args.threads:
        ours, peer, peer_alloc = [], [], []
        for r in range(args.rounds):
            if r % 2 == 0:
                ours.append(time_ours(threads))
                peer.append(time_cv2(threads, True))
                peer_alloc.append(time_cv2(threads, False))
            else:
                peer_alloc.append(time_cv2(threads, False))
                peer.append(time_cv2(threads, True))
                ours.append(time_ours(threads))
        s = ratio_summary(ours, peer)
        s["peer_alloc_median_ms"] = statistics.median(peer_alloc)
        s["ours_mpixel_s"] = w * h / s["ours_median_ms"] / 1e3
        s["peer_mpixel_s"] = w * h / s["peer_median_ms"] / 1e3
        s["samples"] = {"ours_ms": ours, "cv2_dst_ms": peer, "cv2_alloc_ms": peer_alloc}
        results[str(threads)] = s
        print(f"threads {threads}: toolkit kernel {s['ours_median_ms']:.2f} ms ({s['ours_mpixel_s']:.0f} Mpixel/s), "
              f"cv2.transform {s['peer_median_ms']:.2f} ms ({s['peer_mpixel_s']:.0f} Mpixel/s; "
              f"allocating dst {s['peer_alloc_median_ms']:.2f} ms), "
              f"median ratio toolkit/cv2 {s['median_ratio']:.3f} "
              f"(range {s['ratio_min']:.3f}-{s['ratio_max']:.3f}, {s['rounds']} rounds)")
    return {"agreement": agreement, "opencv": cv2.__version__, "by_threads": results}


def run_command(args, toolkit):
    a, bias = lecture_affine(toolkit)
    matrix = color_matrix_arg(a, bias)
    ext = Path(args.image).suffix
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "policy.xml").write_text(POLICY)
        ours_out, im_out = tmp / f"ours{ext}", tmp / f"im{ext}"
        ours_cmd = [str(toolkit), "yuv-invert", args.image, str(ours_out)]
        im_cmd = [CONVERT, args.image, "-color-matrix", matrix, str(im_out)]

        def env_for(threads):
            env = dict(os.environ)
            env.update({"RAYON_NUM_THREADS": str(threads), "MAGICK_THREAD_LIMIT": str(threads),
                        "MAGICK_CONFIGURE_PATH": str(tmp)})
            return env

        subprocess.run(ours_cmd, check=True, env=env_for(2))
        subprocess.run(im_cmd, check=True, env=env_for(2))
        diff = np.abs(read_rgb(ours_out).astype(np.int16) - read_rgb(im_out).astype(np.int16))
        agreement = {"max_abs_diff": int(diff.max()), "samples_differing": float((diff > 0).mean())}
        print(f"ImageMagick vs toolkit output: max |diff| {agreement['max_abs_diff']} level(s), "
              f"{100 * agreement['samples_differing']:.4f}% of samples differ")
        if agreement["max_abs_diff"] > 1:
            sys.exit("ImageMagick's result does not match ours within one level: check the matrix")

        def wall(cmd, env):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
            return (time.perf_counter() - t) * 1e3

        results = {}
        for threads in args.threads:
            env = env_for(threads)
            for _ in range(args.warmup):
                wall(ours_cmd, env)
                wall(im_cmd, env)
            ours, peer = [], []
            for r in range(args.rounds):
                if r % 2 == 0:
                    ours.append(wall(ours_cmd, env))
                    peer.append(wall(im_cmd, env))
                else:
                    peer.append(wall(im_cmd, env))
                    ours.append(wall(ours_cmd, env))
            s = ratio_summary(ours, peer)
            s["samples"] = {"ours_ms": ours, "imagemagick_ms": peer}
            results[str(threads)] = s
            print(f"threads {threads}: toolkit yuv-invert {s['ours_median_ms']:.0f} ms, "
                  f"convert -color-matrix {s['peer_median_ms']:.0f} ms, "
                  f"median ratio toolkit/ImageMagick {s['median_ratio']:.3f} "
                  f"(range {s['ratio_min']:.3f}-{s['ratio_max']:.3f}, {s['rounds']} rounds)")
    im_version = subprocess.run([CONVERT, "-version"], capture_output=True, text=True).stdout.split("\n")[0]
    return {"agreement": agreement, "imagemagick": im_version, "color_matrix": matrix,
            "by_threads": results}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("mode", choices=["kernel", "command"])
    p.add_argument("--image", required=True, help="input image, e.g. ~/peers/data/photo4k.ppm")
    p.add_argument("--threads", type=int, nargs="+", default=[2])
    p.add_argument("--rounds", type=int, default=11, help="alternating rounds (each gives one ratio)")
    p.add_argument("--repeat", type=int, default=9, help="kernel: timed runs per round and side")
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--toolkit", help="toolkit binary (default: $CARGO_TARGET_DIR or target/release)")
    p.add_argument("--json", help="write every sample and summary here")
    args = p.parse_args()
    toolkit = toolkit_path(args.toolkit)
    if not toolkit.exists():
        sys.exit(f"{toolkit} not found: run `cargo build --release` first (or pass --toolkit)")
    report = {"mode": args.mode, "image": args.image, "machine": platform.processor() or platform.machine(),
              "nproc": os.cpu_count(), "date": time.strftime("%Y-%m-%d %H:%M"),
              "toolkit": str(toolkit)}
    report.update(run_kernel(args, toolkit) if args.mode == "kernel" else run_command(args, toolkit))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
