#!/usr/bin/env python3
"""vkmarch against Mitsuba 3 (llvm_ad_rgb) on the same scenes, side by side in one run.

Each scene is rendered by both, one camera ray and one shadow ray a pixel with Lambert shading:
Mitsuba's `direct` integrator (emitter_samples 1, bsdf_samples 0, 1 spp, box filter) against
`vkmarch bench` (1 spp). Materials map k_d * C to Mitsuba's diffuse reflectance rho and each
light's intensity I to the emitter that gives the same radiance (directional: irradiance pi * I,
since a Lambertian surface reflects rho / pi; point: intensity pi * I, with vkmarch's attenuation set to
Mitsuba's inverse square). vkmarch's ambient term, background and specular term have no
counterparts and are set to 0 for both. Mitsuba traces through its own Embree
build. Rounds alternate: a vkmarch process (its frames) and then Mitsuba's renders; medians of
each, Mitsuba's first render (its kernel JIT) apart.

Mitsuba is optional: python3 -m venv V && V/bin/pip install mitsuba, and Debian's libllvm19
(its llvm variant crashes with LLVM 15), with DRJIT_LIBLLVM_PATH pointing at libLLVM.so.19.1
(set here when unset). Without it the script says so and exits 0.

  tests/bench/mitsuba_compare.py [--build build/release] [--rounds 3] [--frames 5] [--scenes ...]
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

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"


def load_mitsuba():
    os.environ.setdefault("DRJIT_LIBLLVM_PATH", LLVM)
    try:
        import mitsuba as mi
        mi.set_variant("llvm_ad_rgb")
        return mi
    except Exception as e:  # absent, or no LLVM it can use
        print(f"mitsuba_compare: Mitsuba's llvm_ad_rgb is not available ({e}); nothing to compare", file=sys.stderr)
        return None


def look_at(cam):
    return dict(origin=cam["position"], target=cam.get("look_at", [0, 0, 0]), up=cam.get("up", [0, 1, 0]))


def material_rho(scene, name):
    m = scene["materials"][name]
    c = m.get("color", [1, 1, 1])
    kd = m.get("kd", 1.0)
    return [kd * x for x in c]


def mitsuba_scene(mi, scene, mesh_ply):
    w, h = scene["image"]["width"], scene["image"]["height"]
    cam = scene["camera"]
    d = {
        "type": "scene",
        "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
        "sensor": {
            "type": "perspective", "fov": cam.get("fov", 45), "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(**look_at(cam)),
            "sampler": {"type": "independent", "sample_count": 1},
            "film": {"type": "hdrfilm", "width": w, "height": h, "rfilter": {"type": "box"}, "pixel_format": "rgb"},
        },
    }
    for i, obj in enumerate(scene["objects"]):
        bsdf = {"type": "diffuse", "reflectance": {"type": "rgb", "value": material_rho(scene, obj["material"])}}
        t = obj["type"]
        if t == "mesh":
            d[f"shape{i}"] = {"type": "ply", "filename": mesh_ply, "bsdf": bsdf, "face_normals": False}
        elif t == "sphere":
            d[f"shape{i}"] = {"type": "sphere", "center": obj["center"], "radius": obj["radius"], "bsdf": bsdf}
        elif t == "plane":
            # A large square through the point, facing the normal (the scenes' planes face +y).
            p = obj.get("point", [0, 0, 0])
            d[f"shape{i}"] = {"type": "rectangle", "bsdf": bsdf,
                              "to_world": mi.ScalarTransform4f().translate(p).rotate([1, 0, 0], -90).scale(1000)}
        else:
            raise SystemExit(f"mitsuba_compare: no Mitsuba counterpart for object type {t}")
    for i, light in enumerate(scene["lights"]):
        intensity = light.get("intensity", 1.0)
        rgb = intensity if isinstance(intensity, list) else [intensity] * 3
        if light["type"] == "directional":
            d[f"light{i}"] = {"type": "directional", "direction": light["direction"],
                              "irradiance": {"type": "rgb", "value": [math.pi * x for x in rgb]}}
        elif light["type"] == "point":
            d[f"light{i}"] = {"type": "point", "position": light["position"],
                              "intensity": {"type": "rgb", "value": [math.pi * x for x in rgb]}}
        else:
            raise SystemExit(f"mitsuba_compare: no Mitsuba counterpart for light type {light['type']}")
    return mi.load_dict(d)


def vkmarch_frames(build, scene_path, frames):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([os.path.join(build, "vkmarch"), "bench", scene_path, "--frames", str(frames), "--quiet",
                        "--json", out.name], check=True, stdout=subprocess.DEVNULL)
        result = json.load(open(out.name))
    s = result["scenes"][0]
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=5, help="frames of each a round")
    ap.add_argument("--scenes", nargs="+", default=["scenes/bench_mesh.json", "scenes/spheres.json"])
    ap.add_argument("--images", help="write both renderers' images of each scene here (EXR) and their mean "
                                     "absolute difference")
    args = ap.parse_args()
    mi = load_mitsuba()
    if mi is None:
        return 0
    import drjit as dr
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for rel in args.scenes:
            scene = json.load(open(os.path.join(ROOT, rel)))
            scene["ambient"] = 0  # no counterparts in Mitsuba's scene: no ambient term, a black background
            scene["background"] = [0, 0, 0]
            for m in scene["materials"].values():
                m["ks"] = 0  # Lambert only: Mitsuba's diffuse BSDF
            for light in scene["lights"]:
                if light["type"] == "point":
                    light["attenuation"] = [1e-9, 0, 1]  # Mitsuba's point lights fall off as 1 / d^2
            flat = os.path.join(tmp, os.path.basename(rel))
            json.dump(scene, open(flat, "w"))
            ply = os.path.join(tmp, "mesh.ply")
            if any(o["type"] == "mesh" for o in scene["objects"]):
                subprocess.run([os.path.join(args.build, "tests", "bench", "export_mesh"), flat, ply], check=True,
                               stdout=subprocess.DEVNULL)
            t0 = time.perf_counter()
            ms = mitsuba_scene(mi, scene, ply)
            load_ms = (time.perf_counter() - t0) * 1e3
            t0 = time.perf_counter()
            img = mi.render(ms, spp=1)
            dr.eval(img)
            dr.sync_thread()
            first_ms = (time.perf_counter() - t0) * 1e3
            ours, theirs, ours_frame = [], [], []
            for _ in range(args.rounds):
                s = vkmarch_frames(args.build, flat, args.frames)
                ours.append(s["dispatch_ms"]["median"])
                ours_frame.append(s["frame_ms"]["median"])
                for _ in range(args.frames):
                    t0 = time.perf_counter()
                    img = mi.render(ms, spp=1, seed=len(theirs) + 1)
                    dr.eval(img)
                    dr.sync_thread()
                    theirs.append((time.perf_counter() - t0) * 1e3)
            if args.images:
                os.makedirs(args.images, exist_ok=True)
                stem = os.path.join(args.images, os.path.splitext(os.path.basename(rel))[0])
                mi.Bitmap(img).write(stem + "_mitsuba.exr")
                subprocess.run([os.path.join(args.build, "vkmarch"), "render", flat, "-q", "-o", stem + "_vkmarch.exr"],
                               check=True)
                # vkmarch's own image metrics (compare), Mitsuba's image as the reference.
                metrics = subprocess.run([os.path.join(args.build, "vkmarch"), "compare", stem + "_vkmarch.exr",
                                          stem + "_mitsuba.exr", "--json", "-"], check=True, capture_output=True,
                                         text=True).stdout
                m = json.loads(metrics[metrics.index("{"):])["metrics"]
                print(f"{rel}: vkmarch against Mitsuba: " + ", ".join(f"{k} {v:.4g}" for k, v in m.items()
                                                                      if isinstance(v, (int, float))))
            rows.append((rel, statistics.median(ours), statistics.median(ours_frame), statistics.median(theirs),
                         load_ms, first_ms))
    print(f"vkmarch ({args.build}) against Mitsuba {mi.__version__} llvm_ad_rgb, {args.rounds} rounds of "
          f"{args.frames} frames, medians, ms")
    print(f"{'scene':28} {'vkmarch dispatch':>16} {'vkmarch frame':>14} {'Mitsuba render':>15} {'ratio':>6} "
          f"{'Mitsuba load':>13} {'Mitsuba 1st':>12}")
    for rel, ours, frame, theirs, load_ms, first_ms in rows:
        print(f"{rel:28} {ours:16.1f} {frame:14.1f} {theirs:15.1f} {frame / theirs:6.2f} {load_ms:13.0f} {first_ms:12.0f}")
    print("ratio: vkmarch frame / Mitsuba render (both whole frames: readback and film included)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
