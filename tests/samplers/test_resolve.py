"""One sampler object, resolved once: `samplers.resolve` and the facts it carries."""

import pickle

import numpy as np
import pytest

import raytrace
import samplers
from analysis.table import applicable_samplers


def _mine(n, dim=2, *, rng=None, batch=None):
    """centred points"""
    shape = (n, dim) if batch is None else (batch, n, dim)
    return np.full(shape, 0.5)


def test_a_name_an_object_and_a_registered_function_resolve_to_one_object():
    entry = samplers.resolve("nrooks")
    assert samplers.resolve(entry) is entry
    assert samplers.resolve(samplers.nrooks) is entry
    assert entry.registered and entry.claims["latin"] is True
    assert np.array_equal(entry(8, 2, rng=3), samplers.nrooks(8, 2, rng=3))


def test_a_bare_callable_gets_the_default_facts_and_nothing_more():
    entry = samplers.resolve(_mine)
    assert (entry.name, entry.summary, entry.registered) == ("_mine", "centred points", False)
    assert entry.compiled is None and entry.dims is None and entry.permuted and not entry.serial
    assert entry.claims == {"replicates_independent": True, "in_unit_cube": True,
                            "unbiased": True, "projections_even": True}
    assert "_mine" not in samplers.names()


@pytest.mark.parametrize("bad", [3, None, 2.5, ["jittered"]])
def test_anything_else_is_a_type_error_naming_what_is_valid(bad):
    with pytest.raises(TypeError, match="sampler must be a name"):
        samplers.resolve(bad)


def test_an_unknown_name_lists_the_valid_ones():
    with pytest.raises(ValueError, match="unknown sampler 'jitterd'.*jittered"):
        samplers.resolve("jitterd")


@pytest.mark.parametrize("name", samplers.names())
def test_registered_samplers_pickle_by_name(name):
    # worker processes receive the very registered object (nqueens' size predicate and
    # the forms' numba builders need not pickle)
    entry = samplers.resolve(name)
    assert pickle.loads(pickle.dumps(entry)) is entry


def test_an_unregistered_object_pickles_with_its_function():
    entry = samplers.resolve(_mine)
    again = pickle.loads(pickle.dumps(entry))
    assert again.function is _mine and not again.registered


def test_register_returns_the_object_and_takes_every_fact_as_a_keyword():
    entry = samplers.register("centred-test", _mine, summary="s", dims=(2,), unbiased=False,
                              sizes=lambda n: n % 2 == 0, claims={"latin": True}, serial=True)
    try:
        assert samplers.resolve("centred-test") is entry
        assert entry.claims["unbiased"] is False and entry.claims["latin"] is True
        assert entry.takes_dim(2) and not entry.takes_dim(3)
        with pytest.raises(ValueError, match="spp=3 is not a sample count sampler 'centred-test'"):
            entry.check_spp(3)
    finally:
        samplers.unregister("centred-test")
    with pytest.raises(TypeError, match="claims must be a dict"):
        samplers.register("centred-test", _mine, claims=["latin"])


@pytest.mark.parametrize("name", ["jittered", "multijitter", "pmj02", "zsobol"])
def test_a_render_is_the_same_for_a_name_its_function_and_its_object(name):
    # a sampler's function now carries its facts, so it is drawn (streams, forms) as its
    # name is; before, a bare function was always drawn by numpy per tile
    scene = raytrace.scene.variant("rect-defocus", resolution=[12, 8])
    strategy = "joint" if samplers.info(name).screen else "shuffled"
    images = [raytrace.render(scene, s, 16, strategy=strategy, rng=5, engine="numpy")
              for s in (name, samplers.get(name), samplers.resolve(name))]
    assert np.array_equal(images[0], images[1]) and np.array_equal(images[0], images[2])


def test_the_table_leaves_out_serial_samplers_by_their_fact_not_their_name():
    samplers.register("slow-test", samplers.get("jittered"), serial=True)
    try:
        left_out = []
        names = applicable_samplers(raytrace.load_scene("checker-tilted"), (4,), "shuffled", left_out)
        reasons = {row["sampler"]: row["reason"] for row in left_out}
        assert reasons["slow-test"].startswith("serial") and reasons["poisson"].startswith("serial")
        assert "slow-test" not in names and "jittered" in names
    finally:
        samplers.unregister("slow-test")
