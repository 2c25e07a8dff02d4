"""A loop of default calls, like for like: `raytrace.render(scene)` against `mi.render`.

What a user gets by default: in one fresh process, 40 calls of samplab's
`raytrace.render(scene, "jittered", 16, rng=i)` (the default sampler, spp and engine
'auto', which starts on numpy and moves to the compiled kernels once the process's
renders reach 2^21 rays) and 40 of Mitsuba 3's `mi.render(scene, spp=16, seed=i)`
with its `stratified` sampler (`llvm_ad_mono`), on the peer scenes at 256 x 256,
alternating in blocks of 5 calls. Prints the total seconds of each loop, their ratio,
and the first and the best call of each. Run with the peers' environment:

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so HOME=build/peers-home \\
        .venv-peers/bin/python benchmarks/default_loop.py
"""

from __future__ import annotations

import time

import _path  # noqa: F401  (must precede the samplers import)
from _path import load_local

CALLS, BLOCK = 40, 5


def main():
    import mitsuba as mi

    mi.set_variant("llvm_ad_mono")
    import raytrace

    peers = load_local("peers")
    cpu_name, load_peer_scene = peers.cpu_name, peers.load_peer_scene

    print(f"# a loop of default calls, 256 x 256, 16 spp, {cpu_name()}")
    print("| scene | samplab loop s | Mitsuba loop s | Mitsuba / samplab | samplab first / best call s "
          "| Mitsuba first / best call s |")
    print("|---|---|---|---|---|---|")
    for name in ("checker-horizon", "rect-lens"):
        scene = load_peer_scene(name)
        peer = load_local("mitsuba_adapter").load(scene, "stratified", 16)
        ours, theirs = [], []
        for start in range(0, CALLS, BLOCK):
            for i in range(start, start + BLOCK):
                t = time.perf_counter()
                raytrace.render(scene, rng=i)
                ours.append(time.perf_counter() - t)
            for i in range(start, start + BLOCK):
                t = time.perf_counter()
                mi.render(peer, spp=16, seed=i).numpy()
                theirs.append(time.perf_counter() - t)
        print(f"| {name} | {sum(ours):.2f} | {sum(theirs):.2f} | {sum(theirs) / sum(ours):.2f} "
              f"| {ours[0]:.3f} / {min(ours):.4f} | {theirs[0]:.3f} / {min(theirs):.4f} |")


if __name__ == "__main__":
    main()
