"""A render stops between chunks once its `raytrace.cancellable` block says so (issue 36:
the explorer's newer request must stop an absurd older one within a second)."""

import threading

import numpy as np
import pytest

import raytrace


def _scene(columns, rows):
    return raytrace.scene.variant("checker-tilted", resolution=[columns, rows])


def _after(calls):
    """A ``cancelled`` that says True from its ``calls + 1``-th question on."""
    asked = []

    def cancelled():
        asked.append(1)
        return len(asked) > calls
    return cancelled, asked


# streamed (a chunk of pixels) and numpy-drawn (a chunk of tiles, 256 pixels at 256 spp)
@pytest.mark.slow
@pytest.mark.parametrize("sampler, spp, size, least", [("jittered", 16, (16, 8), 128),
                                                       ("poisson", 256, (32, 16), 2)])
def test_a_render_asks_before_every_chunk_and_stops_at_the_answer(sampler, spp, size, least):
    scene = _scene(*size)
    whole = raytrace.render(scene, sampler, spp, rng=3, workers=1, chunk_rays=16)
    cancelled, asked = _after(10**9)
    with raytrace.cancellable(cancelled):
        again = raytrace.render(scene, sampler, spp, rng=3, workers=1, chunk_rays=16)
    assert np.array_equal(again, whole) and len(asked) == least      # once a chunk
    cancelled, asked = _after(least // 2)
    with raytrace.cancellable(cancelled), pytest.raises(raytrace.Cancelled):
        raytrace.render(scene, sampler, spp, rng=3, workers=1, chunk_rays=16)
    assert len(asked) == least // 2 + 1                     # no chunk after the answer
    with raytrace.cancellable(_after(least // 2)[0]), pytest.raises(raytrace.Cancelled):
        raytrace.render(scene, sampler, spp, rng=3, workers=2, chunk_rays=16)  # chunk threads
    with raytrace.cancellable(lambda: True), pytest.raises(raytrace.Cancelled):
        raytrace.render_samples(scene, sampler, spp, rng=3, pixels=[(0, 0), (1, 1)])
    # outside the block, and in another thread, nothing asks
    assert np.array_equal(raytrace.render(scene, sampler, spp, rng=3, workers=1), whole)
    with raytrace.cancellable(lambda: True):
        other = []
        thread = threading.Thread(target=lambda: other.append(
            raytrace.render(scene, sampler, spp, rng=3, workers=1)))
        thread.start()
        thread.join()
    assert np.array_equal(other[0], whole)
