"""Side-by-side timings and quality of `toolkit dither` against its peers, in one run, alternated.

Cases (the issue's), on a 4096x4096 photo-like PNG, each command timed as wall time of a
subprocess (decode + quantise/dither + encode), ``rounds`` times, the order of the commands
rotated every round; the median is reported, with the blurred-Oklab error of the result against
the input (``toolkit compare IN OUT --metric delta-e``, sigma 1 pixel):

* ``fs16``: 16 colours generated from the image, Floyd–Steinberg.
  ours ``toolkit dither IN OUT --colors 16``; ImageMagick ``convert IN -dither FloydSteinberg
  -colors 16 OUT``; ``pngquant 16`` (its default Floyd–Steinberg); Pillow ``quantize(16)``
  (and ``dither=FLOYDSTEINBERG``, which current Pillow ignores when it makes the palette: the
  script checks whether each output is dithered, see below).
* ``remap16``: Floyd–Steinberg to a given palette (the 16 colours our first run chose, as a
  swatch PNG): ours ``--palette pal.png``; ImageMagick ``-dither FloydSteinberg -remap pal.png``;
  Pillow ``quantize(palette=..., dither=FLOYDSTEINBERG)``; didder ``-p "HEX ..." edm FloydSteinberg``
  when installed (it has no palette generation).
* ``bayer8``: ordered 8x8. ImageMagick's ``-ordered-dither o8x8`` thresholds each channel to 2
  levels, which is the 8-colour palette ``rgb8``; ours ``--method bayer8 --palette rgb8`` makes
  the same 8 colours. Ours with the 16-colour palette too.

"Dithered?" is measured, not assumed: the share of pixels that differ from the plain nearest
colour (in RGB) of the same palette, computed with ``toolkit dither IN X --palette OUT
--method none --distance rgb --colorspace srgb``. A non-dithering quantiser scores about 0 %.

Setup: see ``benches/peers/yuv_invert.py`` (peers in ``~/peers``, images from
``../shared/tools/make_bench_images.py``) and ``cargo build --release``. Run::

    ~/peers/venv/bin/python benches/peers/dither.py --image ~/peers/data/photo4k.png --rounds 5

``MAGICK_THREAD_LIMIT`` and ``RAYON_NUM_THREADS`` are set to ``--threads`` (default 2).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# The same ImageMagick binary and memory policy as the yuv-invert comparison (this directory is on
# sys.path when the script runs).
from yuv_invert import CONVERT, POLICY

REPO = Path(__file__).resolve().parents[2]
PNGQUANT = "/usr/bin/pngquant"
# didder (Go): `go install github.com/makeworld-the-better-one/didder@latest`; skipped if absent.
DIDDER = shutil.which("didder") or next(
    (str(p) for p in [Path.home() / "go" / "bin" / "didder"] if p.exists()), None)
PILLOW = """
import sys
from PIL import Image
src, dst, mode = sys.argv[1], sys.argv[2], sys.argv[3]
img = Image.open(src).convert("RGB")
if mode == "fs16":
    out = img.quantize(16, dither=Image.Dither.FLOYDSTEINBERG)
elif mode == "iq16":
    import imagequant
    out = imagequant.quantize_pil_image(img.convert("RGBA"), dithering_level=1.0, max_colors=16)
else:
    pal = Image.open(sys.argv[4]).convert("RGB").quantize(16, method=Image.Quantize.MEDIANCUT)
    out = img.quantize(palette=pal, dither=Image.Dither.FLOYDSTEINBERG)
out.save(dst)
"""


def toolkit_path(arg):
    if arg:
        return Path(arg)
    target = os.environ.get("CARGO_TARGET_DIR")
    return Path(target) / "release" / "toolkit" if target else REPO / "target" / "release" / "toolkit"


def timed(cmd, env):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--image", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--toolkit")
    ap.add_argument("--json")
    args = ap.parse_args()
    tk = str(toolkit_path(args.toolkit))
    tmp = Path(tempfile.mkdtemp(prefix="dither-bench-"))
    (tmp / "policy.xml").write_text(POLICY)
    (tmp / "pillow.py").write_text(PILLOW)
    env = dict(os.environ, MAGICK_THREAD_LIMIT=str(args.threads), RAYON_NUM_THREADS=str(args.threads),
               MAGICK_CONFIGURE_PATH=str(tmp), OMP_NUM_THREADS=str(args.threads))
    src = args.image
    pal = tmp / "pal.png"
    subprocess.run([tk, "dither", src, str(tmp / "first.png"), "--colors", "16", "--palette-out", str(pal)],
                   check=True, env=env)
    subprocess.run([tk, "dither", src, str(tmp / "first.png"), "--colors", "16", "--palette-out",
                    str(tmp / "pal.txt")], check=True, env=env)
    hexes = " ".join(line.strip().lstrip("#") for line in (tmp / "pal.txt").read_text().split())
    py = sys.executable
    o = lambda name: str(tmp / name)
    cases = {
        "fs16": {
            "toolkit": [tk, "dither", src, o("tk_fs16.png"), "--colors", "16"],
            "imagemagick": [CONVERT, src, "-dither", "FloydSteinberg", "-colors", "16", o("im_fs16.png")],
            "pngquant": [PNGQUANT, "16", "--force", "--output", o("pq_fs16.png"), src],
            "pillow": [py, o("pillow.py"), src, o("pil_fs16.png"), "fs16"],
            "imagequant-py": [py, o("pillow.py"), src, o("iq_fs16.png"), "iq16"],
        },
        "remap16": {
            "toolkit": [tk, "dither", src, o("tk_remap16.png"), "--palette", str(pal)],
            "imagemagick": [CONVERT, src, "-dither", "FloydSteinberg", "-remap", str(pal), o("im_remap16.png")],
            "pillow": [py, o("pillow.py"), src, o("pil_remap16.png"), "remap16", str(pal)],
        },
        "bayer8": {
            "toolkit rgb8": [tk, "dither", src, o("tk_bayer8_rgb8.png"), "--method", "bayer8", "--palette", "rgb8"],
            "toolkit 16": [tk, "dither", src, o("tk_bayer8_16.png"), "--method", "bayer8", "--palette", str(pal)],
            "imagemagick": [CONVERT, src, "-ordered-dither", "o8x8", o("im_bayer8.png")],
        },
    }
    if DIDDER:
        cases["remap16"]["didder"] = [DIDDER, "-p", hexes, "-i", src, "-o", o("dd_remap16.png"), "edm",
                                      "FloydSteinberg"]
        cases["bayer8"]["didder 16"] = [DIDDER, "-p", hexes, "-i", src, "-o", o("dd_bayer8.png"), "odm",
                                        "bayer", "8x8"]
    times = {c: {n: [] for n in cmds} for c, cmds in cases.items()}
    for r in range(args.rounds):
        for case, cmds in cases.items():
            names = list(cmds)
            names = names[r % len(names):] + names[: r % len(names)]
            for n in names:
                times[case][n].append(timed(cmds[n], env))
    results = []
    for case, cmds in cases.items():
        for n, cmd in cmds.items():
            if n.startswith("didder"):
                out = cmd[cmd.index("-o") + 1]
            else:
                out = {"pngquant": cmd[4], "pillow": cmd[3], "imagequant-py": cmd[3]}.get(
                    n, cmd[3] if n.startswith("toolkit") else cmd[-1])
            de = float(subprocess.run([tk, "compare", src, out, "--metric", "delta-e"], check=True,
                                      capture_output=True, text=True, env=env).stdout)
            near = o("near.png")
            subprocess.run([tk, "dither", src, near, "--palette", out, "--method", "none", "--distance", "rgb",
                            "--colorspace", "srgb"], check=True, env=env)
            share = share_differing(out, near)
            results.append({"case": case, "tool": n, "median_s": statistics.median(times[case][n]),
                            "runs_s": times[case][n], "delta_e": de, "dithered_share": share})
    for r in results:
        print(f"{r['case']:8} {r['tool']:14} {r['median_s']:7.3f} s  ΔE {r['delta_e']:.5f}  "
              f"differs from nearest: {100 * r['dithered_share']:5.1f} %")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))


def share_differing(a, b):
    """Share of pixels where images a and b differ, via Pillow (both are small-palette images)."""
    from PIL import Image, ImageChops
    ia, ib = Image.open(a).convert("RGB"), Image.open(b).convert("RGB")
    diff = ImageChops.difference(ia, ib).convert("L").point(lambda v: 255 if v else 0)
    hist = diff.histogram()
    return hist[255] / (ia.width * ia.height)


if __name__ == "__main__":
    main()
