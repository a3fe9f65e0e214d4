"""The ProMP half of the documented several-demonstrations example, as written."""

import numpy as np
from several_demos_support import via_point_demos

import primitives as pm


def test_promp_half_of_the_several_demonstrations_example():
    demos, vias = via_point_demos()

    promp = pm.promp.ProMP(n_dims=2, n_basis=20).fit(demos)
    assert promp.std(0.5)[1] > 0.05
    assert promp.std(0.25)[0] < 0.01
    new = promp.condition(t=0.5, position=[0.5, 1.0], std=1e-3)
    assert np.allclose(new.mean(0.5), [0.5, 1.0], atol=2e-3)
    paths = new.sample(10, times=np.linspace(0, 1, 101), seed=1)
    assert paths.shape == (10, 101, 2)
    # independent truths behind the asserts: the via-points' spread (std 0.1 by construction)
    assert abs(promp.std(0.5)[1] - np.std(vias, axis=0, ddof=1)[1]) < 0.02
    assert np.allclose(promp.mean(0.5), np.mean(vias, axis=0), atol=0.01)
