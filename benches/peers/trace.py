"""Side by side, same machine, one run: our tracer against Embree (closest hit on the very same
rays) and Mitsuba 3 (the same mesh, camera and light, shaded, 1 sample per pixel).

For each case (the course dragon scene; a generated icosphere of 1 310 720 triangles):

1. ``toolkit bench trace CASE --write-rays DIR`` writes the 1920x1080 primary rays of the scene's
   camera (f32 origin + unit direction per pixel centre), the triangle mesh and the camera/light.
2. Each round, in alternating order:
   * ours: ``toolkit bench trace CASE --threads 1,2 --shade --direct-only --json`` (closest-hit
     Mrays/s of the primary rays, and the shaded render's M samples/s, per thread count; trace
     time only, the BVH build is reported apart). ``--direct-only`` renders without mirror and
     refraction rays (max_depth 0), the work Mitsuba's ``direct`` integrator does: the course
     dragon's materials reflect, which as written costs 2.66 rays per sample against ~1.6;
   * Embree 4 through ``embreex``: ``scene.run(origins, dirs, output=1)`` on the same arrays, 1
     thread, and 2 Python threads each casting half (``run`` releases the GIL); the scene is
     built (committed) once, before the rounds, and its build time reported;
   * Mitsuba 3 ``scalar_rgb`` and ``llvm_ad_rgb``, each in its own process (a variant is
     process-wide): the mesh from PLY with face normals, a **two-sided** diffuse BSDF (ours is
     two-sided; a bare ``diffuse`` is black from behind, and the dragon's floor faces down), the
     scene's directional light, integrator ``direct`` with one emitter sample and no BSDF sample
     (a primary ray plus a shadow ray, as ours), ``perspective`` camera with the same eye,
     target, up and vertical field of view, 1 spp, box filter; ``dr.set_thread_count(T)`` sets
     its threads (checked with ``dr.thread_count()``; the CPU seconds per wall second of its
     renders are printed as "cores busy"). The render is timed after the scene is loaded (the
     median of ``--mitsuba-renders`` renders after one warm-up render, which for llvm includes
     compiling the kernel); load time reported apart.
3. The median over rounds of each ratio ours/theirs (> 1: ours faster), and of the CPU-time
   ratios theirs/ours (CPU seconds per cast or render: ours those of its worker threads from
   ``/proc``, which leaves out the BVH build on the calling thread as the wall time does;
   Embree's and Mitsuba's every thread's from ``time.process_time()``; > 1: ours spends less). On a machine shared with other jobs a process waits for a core for a share of its
   wall time that changes from run to run; CPU time does not count the waiting, so on one thread
   its ratio estimates the quiet-machine ratio (cache and hyper-thread sharing still count).

Hit counts and mean hit distances of ours and Embree's are printed so a reader can see that the
two cast the same rays at the same mesh.

Setup: ``~/peers/venv/bin/pip install embreex trimesh mitsuba`` (and Debian's ``libllvm19``),
``cargo build --release``. Run::

    ~/peers/venv/bin/python benches/peers/trace.py --rounds 5
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
DRAGON = REPO.parent / "shared" / "scenes" / "guy2017" / "dragon.scn"

MITSUBA = r"""
import json, sys, time
from pathlib import Path
import numpy as np
import drjit as dr
import mitsuba as mi
variant, threads, d, renders = sys.argv[1], int(sys.argv[2]), Path(sys.argv[3]), int(sys.argv[4])
mi.set_variant(variant)
dr.set_thread_count(threads)
cam = json.loads((d / "camera.json").read_text())
light = cam["directional_lights"][0]
start = time.perf_counter()
scene = mi.load_dict({
    "type": "scene",
    "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
    "sensor": {
        "type": "perspective",
        "fov": cam["fov_y_deg"],
        "fov_axis": "y",
        "to_world": mi.ScalarTransform4f().look_at(
            origin=cam["eye"], target=cam["target"], up=cam["up"]),
        "film": {"type": "hdrfilm", "width": cam["width"], "height": cam["height"],
                 "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        "sampler": {"type": "independent", "sample_count": 1},
    },
    # Two-sided, as ours: a bare `diffuse` is black seen from behind (the dragon's floor is
    # wound facing down, so it rendered 12 % of the pixels lit against ours 59 %).
    "mesh": {"type": "ply", "filename": str(d / "mesh.ply"), "face_normals": True,
             "bsdf": {"type": "twosided", "bsdf": {
                 "type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.8, 0.8]}}}},
    "light": {"type": "directional", "direction": light["direction"],
              "irradiance": {"type": "rgb", "value": light["color"]}},
})
load_s = time.perf_counter() - start
times, cpu = [], []
for k in range(renders + 1):
    start, start_cpu = time.perf_counter(), time.process_time()
    img = mi.render(scene, spp=1, seed=k)
    arr = np.asarray(img)
    times.append(time.perf_counter() - start)
    cpu.append(time.process_time() - start_cpu)
lit = float((arr.sum(axis=2) > 0).mean())
print(json.dumps({"load_s": load_s, "first_s": times[0], "render_s": times[1:], "cpu_s": cpu[1:],
                  "thread_count": dr.thread_count(), "lit_share": lit,
                  "mean": float(arr.mean())}))
"""


def ours(toolkit, case, threads, repeat):
    out = subprocess.run(
        [toolkit, "bench", "trace", *case, "--threads", ",".join(map(str, threads)),
         "--repeat", str(repeat), "--shade", "--direct-only", "--json"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


class Embree:
    """The mesh as an Embree scene (built and committed once) and the rays as arrays."""

    def __init__(self, d):
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh
        rays = np.load(d / "rays.npy")
        self.origins = np.ascontiguousarray(rays[:, :3])
        self.dirs = np.ascontiguousarray(rays[:, 3:])
        vertices = np.load(d / "vertices.npy")
        faces = np.load(d / "faces.npy")
        start = time.perf_counter()
        self.scene = rtcore_scene.EmbreeScene()
        TriangleMesh(self.scene, vertices, faces)
        self.scene.run(self.origins[:1], self.dirs[:1])  # commits (builds) the scene
        self.build_s = time.perf_counter() - start
        self.triangles = len(faces)

    def cast(self, threads):
        """Wall and CPU seconds to cast every ray with `threads` Python threads over equal
        slices, the hit count and mean hit distance."""
        n = len(self.origins)
        bounds = [n * k // threads for k in range(threads + 1)]
        results = [None] * threads

        def work(k):
            a, b = bounds[k], bounds[k + 1]
            results[k] = self.scene.run(self.origins[a:b], self.dirs[a:b], output=1)

        start, start_cpu = time.perf_counter(), time.process_time()
        if threads == 1:
            work(0)
        else:
            pool = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
            for t in pool:
                t.start()
            for t in pool:
                t.join()
        elapsed, cpu = time.perf_counter() - start, time.process_time() - start_cpu
        prim = np.concatenate([r["primID"] for r in results])
        tfar = np.concatenate([r["tfar"] for r in results])
        hit = prim >= 0
        return elapsed, cpu, int(hit.sum()), float(tfar[hit].astype(np.float64).mean())


def mitsuba(variant, threads, d, renders):
    out = subprocess.run([sys.executable, "-c", MITSUBA, variant, str(threads), str(d), str(renders)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--toolkit", default=str(Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
                                            / "release" / "toolkit"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=3, help="our timed runs per round (median)")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--cases", default="dragon,icosphere8")
    ap.add_argument("--mitsuba-renders", type=int, default=3,
                    help="Mitsuba's timed renders per process after the warm-up (median)")
    ap.add_argument("--no-mitsuba-scalar", action="store_true",
                    help="skip scalar_rgb (slow: about 1 s per render per core)")
    args = ap.parse_args()
    threads = [int(t) for t in args.threads.split(",")]
    cases = {"dragon": [str(DRAGON)], "icosphere8": ["--icosphere", "8"]}
    variants = ["llvm_ad_rgb"] if args.no_mitsuba_scalar else ["scalar_rgb", "llvm_ad_rgb"]
    import trimesh
    for name in args.cases.split(","):
        case = cases[name]
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            subprocess.run([args.toolkit, "bench", "trace", *case, "--write-rays", str(d),
                            "--threads", "1", "--repeat", "1", "--warmup", "0"],
                           check=True, capture_output=True)
            mesh = trimesh.Trimesh(np.load(d / "vertices.npy"), np.load(d / "faces.npy"), process=False)
            mesh.export(d / "mesh.ply")
            embree = Embree(d)
            print(f"== {name}: {embree.triangles} triangles, {len(embree.origins)} rays; "
                  f"Embree build+commit {embree.build_s * 1e3:.0f} ms", flush=True)
            rows = {}  # (what, threads) -> list of per-round values
            ratios = {}

            def add(table, key, value):
                table.setdefault(key, []).append(value)

            for r in range(args.rounds):
                steps = ["ours", "embree", "mitsuba"]
                steps = steps[r % 3:] + steps[:r % 3]  # rotate the order every round
                got = {}
                for step in steps:
                    if step == "ours":
                        rep = ours(args.toolkit, case, threads, args.repeat)
                        got["ours"] = rep
                    elif step == "embree":
                        for t in threads:
                            s, cpu, hits, mean_t = embree.cast(t)
                            got[("embree", t)] = (len(embree.origins) / s / 1e6, cpu, hits, mean_t)
                    else:
                        for v in variants:
                            for t in threads:
                                m = mitsuba(v, t, d, args.mitsuba_renders)
                                if m["thread_count"] != t:
                                    sys.exit(f"mitsuba {v}: asked for {t} threads, "
                                             f"drjit reports {m['thread_count']}")
                                got[(v, t)] = m
                rep = got["ours"]
                line = [f"round {r + 1}:"]
                for row in rep["rows"]:
                    t = row["threads"]
                    e_mrays, e_cpu, e_hits, e_t = got[("embree", t)]
                    add(rows, ("ours closest hit", t), row["mrays_per_s"])
                    add(rows, ("embree closest hit", t), e_mrays)
                    add(ratios, ("closest hit ours/embree", t), row["mrays_per_s"] / e_mrays)
                    # CPU seconds per cast, theirs over ours (> 1: ours spends less): on a
                    # machine shared with other work, the ratio waiting for a core cannot skew.
                    if row["cpu_ms"]:
                        add(ratios, ("closest hit CPU embree/ours", t), e_cpu * 1e3 / row["cpu_ms"])
                    ours_shade = row["shade"]["msamples_per_s"]
                    add(rows, ("ours shaded", t), ours_shade)
                    line.append(f"T{t} ours {row['mrays_per_s']:.2f} embree {e_mrays:.2f} Mrays/s;"
                                f" shaded ours {ours_shade:.2f}")
                    for v in variants:
                        m = got[(v, t)]
                        msps = rep["width"] * rep["height"] / statistics.median(m["render_s"]) / 1e6
                        add(rows, (f"mitsuba {v}", t), msps)
                        add(rows, (f"mitsuba {v} load s", t), m["load_s"])
                        add(rows, (f"mitsuba {v} first render s", t), m["first_s"])
                        # CPU seconds per wall second of the timed renders: the cores it used.
                        add(rows, (f"mitsuba {v} cores busy", t),
                            statistics.median(m["cpu_s"]) / statistics.median(m["render_s"]))
                        add(ratios, (f"shaded ours/mitsuba {v}", t), ours_shade / msps)
                        if row["shade"]["cpu_ms"]:
                            add(ratios, (f"shaded CPU mitsuba {v}/ours", t),
                                statistics.median(m["cpu_s"]) * 1e3 / row["shade"]["cpu_ms"])
                        line.append(f"{v} {msps:.2f} M samples/s")
                    if r == 0:
                        print(f"  T{t} hits: ours {rep['hits']} (mean t {rep['mean_hit_t']:.5f}), "
                              f"embree {e_hits} (mean t {e_t:.5f})")
                        pixels = rep["width"] * rep["height"]
                        # Mitsuba's `direct` traces a shadow ray from every surface hit (the
                        # BSDF zeroes the back-lit ones afterwards); ours only where N·L > 0.
                        print(f"  T{t} rays/sample: ours {row['shade']['rays_per_sample']:.3f}, "
                              f"mitsuba {1 + e_hits / pixels:.3f}; lit share mitsuba " + ", ".join(
                                  f"{v} {got[(v, t)]['lit_share']:.4f}" for v in variants))
                print(" ".join(line), flush=True)
            builds = ", ".join(f"{r['bvh_build_ms']:.1f} ms on {r['threads']} thread(s)"
                               for r in rep["rows"])
            print(f"  ours: BVH build {builds}, "
                  f"{rep['bvh_bytes_per_triangle']:.1f} bytes/triangle; "
                  f"rays/sample shaded {rep['rows'][0]['shade']['rays_per_sample']:.2f}")
            print("  medians over rounds:")
            for (what, t), vals in sorted(rows.items()):
                print(f"    {what:40s} T{t}: {statistics.median(vals):.3f}")
            for (what, t), vals in sorted(ratios.items()):
                print(f"    RATIO {what:34s} T{t}: {statistics.median(vals):.2f}x "
                      f"(rounds: {', '.join(f'{v:.2f}' for v in vals)})")


if __name__ == "__main__":
    main()
