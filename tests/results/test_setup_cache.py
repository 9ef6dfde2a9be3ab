"""On-disk cache of the track model and contact table: bit-identical loads, corrupt entries rebuilt."""

import numpy as np
import pytest

from flexrail import cache, load_config
from flexrail.contact.table import ContactTable, build_contact_table
from flexrail.solver import build as B
from flexrail.track.model import TrackModel


def _assert_same(a, b):
    assert type(a) is type(b) and a._fields == b._fields
    for name, x, y in zip(a._fields, a, b):
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape and x.flags.c_contiguous == y.flags.c_contiguous, name
            assert y.flags.writeable, name
            assert np.array_equal(x.view(np.uint8), y.view(np.uint8)), name  # bit for bit
        else:
            assert type(x) is type(y) and (x == y or (x != x and y != y)), name


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", str(tmp_path / "cache"))
    B._track.cache_clear()
    B._table.cache_clear()
    yield tmp_path / "cache"
    B._track.cache_clear()
    B._table.cache_clear()


def _entries(folder, kind):
    return sorted(folder.glob(f"{kind}-*.npz"))


def test_cached_track_equals_a_fresh_build(cache_dir):
    spec = load_config(overrides=["track.window_length=20"])  # a small ring: quick to build
    js = spec.track.model_dump_json()
    fresh = B._build_track(js)
    first = B._track(js)  # miss: builds and stores
    (entry,) = _entries(cache_dir, "track")
    B._track.cache_clear()
    loaded = B._track(js)  # hit
    _assert_same(fresh, first)
    _assert_same(fresh, loaded)
    # a corrupt entry is ignored, rebuilt and overwritten
    entry.write_bytes(b"not a zip file")
    B._track.cache_clear()
    _assert_same(fresh, B._track(js))
    _assert_same(fresh, cache.load(entry, TrackModel))


def test_cached_contact_table_equals_a_fresh_build_and_follows_profile_files(cache_dir, tmp_path):
    from flexrail.contact.profiles import get_wheel_profile

    spec = load_config(overrides=["contact.table_lateral_step=1e-3", "contact.table_roll_step=5e-3"])
    g = spec.vehicle.geometry
    args = (spec.contact.model_dump_json(), g.wheel_radius, g.half_rolling_circle_distance)
    fresh = build_contact_table(spec.contact, g.wheel_radius, g.half_rolling_circle_distance)
    B._table(*args)
    B._table.cache_clear()
    _assert_same(fresh, B._table(*args))
    (entry,) = _entries(cache_dir, "contact")
    entry.write_bytes(entry.read_bytes()[:100])  # truncated
    B._table.cache_clear()
    _assert_same(fresh, B._table(*args))
    assert isinstance(cache.load(entry, ContactTable), ContactTable)

    # a profile given as a file: its contents are part of the key
    lma = get_wheel_profile("LMA")
    path = tmp_path / "wheel.txt"
    np.savetxt(path, np.column_stack([lma.y, lma.z]) * 1e3)
    s2 = load_config(overrides=[*["contact.table_lateral_step=1e-3", "contact.table_roll_step=5e-3"],
                                f"contact.wheel_profile='{path}'"])
    a2 = (s2.contact.model_dump_json(), g.wheel_radius, g.half_rolling_circle_distance)
    B._table(*a2)
    assert len(_entries(cache_dir, "contact")) == 2
    np.savetxt(path, np.column_stack([lma.y, lma.z + 1e-4]) * 1e3)  # same path, other profile
    B._table.cache_clear()
    B._table(*a2)
    assert len(_entries(cache_dir, "contact")) == 3


def test_empty_cache_dir_switches_the_cache_off(monkeypatch, tmp_path):
    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", "")
    assert cache.cache_dir() is None
    calls = []
    assert cache.cached("x", "k", TrackModel, lambda: calls.append(1) or "built") == "built"
    assert calls == [1]


def _assert_same_tree(a, b, where="sim"):
    """Nested NamedTuples / arrays / scalars equal bit for bit (spec objects compared by value)."""
    if isinstance(a, tuple) and hasattr(a, "_fields"):
        assert type(a) is type(b), where
        for name, x, y in zip(a._fields, a, b):
            _assert_same_tree(x, y, f"{where}.{name}")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape and a.flags.c_contiguous == b.flags.c_contiguous, where
        assert np.array_equal(a.view(np.uint8), b.view(np.uint8)), where
    else:
        assert type(a) is type(b) and (a == b or (a != a and b != b)), where


def test_cached_roots_equal_a_fresh_search(cache_dir):
    from flexrail.wheelset.modes import AxleData
    from flexrail.wheelset.roots import Roots, cached_roots, find_roots

    d = AxleData.from_spec(load_config().axle, "horizontal")
    fresh = find_roots(d.ratios, d.mu, d.jr, 4)
    first = cached_roots(d.ratios, d.mu, d.jr, 4)  # miss
    (entry,) = _entries(cache_dir, "roots")
    loaded = cached_roots(d.ratios, d.mu, d.jr, 4)  # hit
    for got in (first, loaded):
        assert got.dtype == fresh.dtype and got.shape == fresh.shape
        assert np.array_equal(got.view(np.uint8), fresh.view(np.uint8))
    assert np.array_equal(cache.load(entry, Roots).alpha, fresh)
    cached_roots(d.ratios, d.mu, d.jr, 3)  # another input, another entry
    cached_roots(d.ratios, d.mu * (1 + 1e-15), d.jr, 3)
    assert len(_entries(cache_dir, "roots")) == 3
    entry.write_bytes(b"garbage")  # rebuilt and overwritten
    assert np.array_equal(cached_roots(d.ratios, d.mu, d.jr, 4), fresh)
    assert np.array_equal(cache.load(entry, Roots).alpha, fresh)


def test_cached_step_checks_equal_a_fresh_check(cache_dir, monkeypatch):
    # the time-step checks (track radius with the contact springs, the rail head's Maxwell radius) are
    # pure functions of the track spec, the springs and the step: a later process loads them
    from flexrail.solver import stability as ST

    sim = B.build_simulation(load_config(overrides=["solver.duration=0.001"]))

    def check():
        ST._track_check.cache_clear()
        ST._maxwell_head_radius.cache_clear()
        return ST.check_time_step(sim), ST.lateral_creep_bound(sim, ST.contact_coupling(sim), 1.2e-4)

    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", "")  # cache off: computed
    fresh = check()
    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", str(cache_dir))
    first = check()  # computed and stored
    entries = _entries(cache_dir, "step")
    assert len(entries) >= 3  # the track check, the head radius at 1e-4 s and at the steps of the 1.2e-4 s bisection
    calls = []
    monkeypatch.setattr(ST, "maxwell_head_radius", lambda *a: calls.append(a) or 0.0)
    monkeypatch.setattr(ST, "_track_check_built", lambda *a: calls.append(a) or (True, 1.0e5, 1.0))
    loaded = check()  # every entry from disk: nothing computed
    assert calls == [] and first == fresh and loaded == fresh
    for e in entries:
        e.write_bytes(b"garbage")  # rebuilt, here by the patched functions: so the entries were used
    assert check() != fresh and calls


def test_cached_random_irregularity_equals_the_series(cache_dir):
    from flexrail.excitation.rails import irregularity_components, random_components
    from flexrail.excitation.sampling import components_on_grid
    from flexrail.excitation.spectra import spectrum_for

    irr = load_config().excitation.irregularity
    band = (irr.wavelength_min, irr.wavelength_max)
    fresh = components_on_grid(spectrum_for(irr), band, irr.seed, 3.0, 2001, 0.05)
    for _ in range(2):  # miss, then hit
        got = random_components(irr, 3.0, 2001, 0.05)
        assert got.dtype == fresh.dtype and got.shape == fresh.shape and got.flags.c_contiguous
        assert np.array_equal(got.view(np.uint8), fresh.view(np.uint8))
    assert len(_entries(cache_dir, "irregularity")) == 1
    # the scale is applied after the cache: same entry, scaled values
    scaled = irregularity_components(irr.model_copy(update={"scale": 2.0}), 3.0, 2001, 0.05)
    assert np.array_equal(scaled, fresh * 2.0)
    assert len(_entries(cache_dir, "irregularity")) == 1
    random_components(irr.model_copy(update={"seed": irr.seed + 1}), 3.0, 2001, 0.05)
    random_components(irr, 3.0, 2002, 0.05)
    assert len(_entries(cache_dir, "irregularity")) == 3


def test_cached_build_simulation_equals_an_uncached_one(cache_dir, monkeypatch):
    overrides = ["track.window_length=21.6", "solver.duration=0.5"]
    spec = load_config(overrides=overrides)
    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", "")
    fresh = B.build_simulation(spec)
    monkeypatch.setenv("FLEXRAIL_CACHE_DIR", str(cache_dir))
    B._track.cache_clear()
    B._table.cache_clear()
    first = B.build_simulation(spec)  # every set-up cache misses
    for kind in ("track", "contact", "roots", "irregularity"):
        assert _entries(cache_dir, kind), kind
    B._track.cache_clear()
    B._table.cache_clear()
    loaded = B.build_simulation(spec)  # every one hits
    for got in (first, loaded):
        _assert_same_tree(fresh.model, got.model)
        _assert_same_tree(fresh.vehicle, got.vehicle, "vehicle")
        assert got.spec == fresh.spec
