"""rovers.simulation._Samples: the output samples of the chunks so far, extended at every chunk (the stop rules
read them after each one): never the arrays of an earlier chunk, the shared boundary sample once, NaN where a
chunk lacks an output."""
from types import SimpleNamespace

import numpy as np

from rovers.simulation import _Samples


def chunk(t0, t1, n, outputs):
    t = np.linspace(t0, t1, n)
    return SimpleNamespace(t=t, y=np.vstack([t, 2.0 * t]), outputs={k: f(t) for k, f in outputs.items()})


def test_each_chunk_extends_the_samples_and_a_missing_output_is_nan():
    samples = _Samples(2)
    g1, g2 = np.array([0.0, 0.0, -3.71]), np.array([0.0, -1.0, -3.5])
    samples.add(chunk(0.0, 1.0, 3, {"a": lambda t: t + 10.0}), g1)
    t, y, out, g = samples.arrays()
    assert t.tolist() == [0.0, 0.5, 1.0] and out["a"].tolist() == [10.0, 10.5, 11.0] and g.shape == (3, 3)
    samples.add(chunk(1.0, 2.0, 3, {"a": lambda t: t + 10.0, "b": lambda t: -t}), g2)
    t2, y2, out2, g2_all = samples.arrays()
    assert t2.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]                       # the boundary sample once
    assert np.array_equal(y2, np.vstack([t2, 2.0 * t2]))
    assert out2["a"].tolist() == [10.0, 10.5, 11.0, 11.5, 12.0]
    assert np.isnan(out2["b"][:3]).all() and out2["b"][3:].tolist() == [-1.5, -2.0]
    assert np.array_equal(g2_all, np.vstack([np.repeat(g1[None], 3, axis=0), np.repeat(g2[None], 2, axis=0)]))
    assert t.tolist() == [0.0, 0.5, 1.0] and out["a"].size == 3          # what was read before is unchanged
    samples.add(chunk(2.0, 3.0, 2, {"b": lambda t: -t}), g2)
    out3 = samples.arrays()[2]
    assert np.isnan(out3["a"][-1]) and out3["b"][-1] == -3.0 and out3["a"].size == out3["b"].size == 6
