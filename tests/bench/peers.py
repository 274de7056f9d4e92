#!/usr/bin/env python3
"""Issue 15's table, measured in one run: vkmarch against the renderers a user would pick instead.

Runs, one after the other on this machine: embree_compare (the 1M-triangle frame against Embree's
one-ray API), bench_bvh_build (BVH builds against Embree's qualities), bench_minimal (the spheres
scene against a minimal one-file shader, and the all-SDF scene against a one-file sphere tracer),
mitsuba_compare.py under the Python that has Mitsuba
(--mitsuba-python; skipped with a note without it) and `vkmarch bench` for the mesh write, the
frame overhead. Prints a Markdown table and writes it as JSON (--json) and
as a bar chart (--chart PNG, by tests/bench/bench_chart).

  tests/bench/peers.py [--build build/release] [--mitsuba-python V/bin/python] [--json F] [--chart F.png]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cmd, **kw):
    print("+ " + " ".join(cmd), file=sys.stderr, flush=True)
    return subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=ROOT, **kw).stdout


def number(pattern, text):
    m = re.search(pattern, text, re.MULTILINE)
    if not m:
        raise SystemExit(f"peers: no match for {pattern!r} in:\n{text}")
    return float(m.group(1))


def vkmarch_bench(build, scene, frames):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        run([os.path.join(build, "vkmarch"), "bench", scene, "--frames", str(frames), "--quiet", "--json", out.name])
        return json.load(open(out.name))["scenes"][0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--mitsuba-python", help="a Python with Mitsuba 3 installed (pip install mitsuba)")
    ap.add_argument("--frames", type=int, default=7)
    ap.add_argument("--json", help="write the rows here")
    ap.add_argument("--chart", help="draw the rows as a bar chart here (PNG)")
    args = ap.parse_args()
    bench = os.path.join(args.build, "tests", "bench")
    rows = []  # work, vkmarch ms, peer, peer ms, target

    embree = run([os.path.join(bench, "embree_compare"), "--frames", str(args.frames)])
    ours_frame = number(r"^vkmarch \(.*\): ([0-9.]+) ms/frame", embree)
    rows.append(("1M-triangle frame (bench_mesh.json)", ours_frame, "Embree 3 rtcIntersect1",
                 number(r"^Embree 3 \(.*\): ([0-9.]+) ms/frame", embree), "<= Mitsuba llvm"))

    build_out = run([os.path.join(bench, "bench_bvh_build"), "--runs", "5"])
    # The default bottom level: the binary build collapsed to 4 wide (Embree's trees are wide too).
    ours_build = number(r"^vkmarch balanced, 4-wide\s+([0-9.]+)", build_out)
    rows.append(("BVH build, 1M triangles (balanced, 4-wide)", ours_build, "Embree MEDIUM",
                 number(r"^Embree MEDIUM\s+([0-9.]+)", build_out), "<= Embree MEDIUM"))
    rows.append(("BVH build, 1M triangles (fast, 4-wide)", number(r"^vkmarch fast, 4-wide\s+([0-9.]+)", build_out),
                 "Embree LOW", number(r"^Embree LOW\s+([0-9.]+)", build_out), ""))

    mesh = vkmarch_bench(args.build, "scenes/bench_mesh.json", 3)
    # Builds before the write was timed apart: the scene-buffer step less the BVH build.
    write = mesh["mesh"].get("write_ms", mesh["upload_ms"] - mesh["mesh"]["bvh_build_ms"])
    rows.append(("mesh write into device memory (1M triangles, after the build)", write, "", None, "< 100"))

    minimal = run([os.path.join(bench, "bench_minimal"), "--frames", str(args.frames)])
    ours_spheres = number(r"^engine .*median\s+([0-9.]+)", minimal)
    rows.append(("spheres.json dispatch", ours_spheres, "minimal one-file shader",
                 number(r"^minimal .*median\s+([0-9.]+)", minimal), "<= 30"))

    spheres = vkmarch_bench(args.build, "scenes/spheres.json", args.frames)
    rows.append(("frame overhead at 1080p (frame - dispatch, spheres.json)",
                 spheres["frame_ms"]["median"] - spheres["dispatch_ms"]["median"], "", None, "< 3"))
    sdf = run([os.path.join(bench, "bench_minimal"), "--sdf", "--frames", str(args.frames)])
    rows.append(("all-SDF dispatch (ground marched)", number(r"^engine .*median\s+([0-9.]+)", sdf),
                 "one-file sphere tracer", number(r"^minimal .*median\s+([0-9.]+)", sdf), "<= 120"))

    if args.mitsuba_python:
        out = run([args.mitsuba_python, os.path.join(ROOT, "tests", "bench", "mitsuba_compare.py"), "--build",
                   args.build, "--rounds", "3", "--frames", "3"])
        for scene, label in (("bench_mesh", "1M-triangle frame (bench_mesh.json)"), ("spheres", "spheres.json frame")):
            m = re.search(rf"^scenes/{scene}\.json\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+)", out, re.MULTILINE)
            if m:
                rows.append((label, float(m.group(2)), "Mitsuba 3 llvm_ad_rgb", float(m.group(3)), ""))
    else:
        print("peers: no --mitsuba-python: the Mitsuba rows are left out", file=sys.stderr)

    print("| work | vkmarch ms | peer | peer ms | vkmarch / peer | target |")
    print("|---|---:|---|---:|---:|---|")
    for work, ours, peer, theirs, target in rows:
        ratio = f"{ours / theirs:.2f}" if theirs else ""
        print(f"| {work} | {ours:.1f} | {peer} | {'' if theirs is None else f'{theirs:.1f}'} | {ratio} | {target} |")
    table = [{"work": w, "vkmarch_ms": o, "peer": p, "peer_ms": t, "target": g} for w, o, p, t, g in rows]
    if args.json:
        json.dump({"rows": table}, open(args.json, "w"), indent=1)
    if args.chart:
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump({"rows": [r for r in table if r["peer_ms"]]}, f)
        run([os.path.join(bench, "bench_chart"), f.name, args.chart])
        os.unlink(f.name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
