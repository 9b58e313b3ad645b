"""A plant written in Python reproduces the same plant written as equations in a scenario file."""

import math
import pickle

import numpy as np
import pytest

import lacs

W = [[1.8, 0.3, 0.5], [0.3, 0.6, 0.2], [0.5, 0.2, 1.2]]


def ch4_3d(t, x, u):
    """The dynamics of examples/ch4-3d-state-space.toml, (4.102) with the printed A(t)."""
    r1, r2, r3 = x
    wu = [W[i][0] * u[0] + W[i][1] * u[1] + W[i][2] * u[2] for i in range(3)]
    return [
        math.sin(t) * r1 + wu[0] + r1**2 + r2**2 + r3**2 + math.sin(r1) * r1 * r2 + r3,
        math.cos(t) * r2 + wu[1] + r3**2 + r1 * r2 + 1 - math.exp(-3 * t),
        math.cos(2 * t) * r3 + wu[2] + r2**3 + 0.1 * r3 * math.cos(2 * t),
    ]


@pytest.fixture(scope="module")
def base(root):
    return lacs.Scenario.from_toml(str(root / "examples" / "ch4-3d-state-space.toml")).with_(
        simulation__horizon_s=2.0
    )


def plant(**kw):
    return lacs.Plant.from_callable(ch4_3d, 3, 3, state_names=["r1", "r2", "r3"], name="ch4-3d-py",
                                    output_matrix=np.eye(3), input_matrix=np.eye(3), **kw)


def test_python_plant_matches_the_equation_plant(base):
    sc = base.with_plant(plant(), [0.0, 0.0, 0.0])
    assert sc.python_plant == "ch4-3d-py"
    a, b = lacs.run(base), lacs.run(sc)
    assert a.status == b.status == "completed"
    assert a.columns == b.columns
    assert b.summary["plant"] == "ch4-3d-py"
    for name in ("y1", "y2", "y3", "u1", "u3"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-9, atol=1e-9, err_msg=name)
    # overrides keep the plant
    c = lacs.run(sc.with_(controller__gamma=2e5))
    assert c.summary["plant"] == "ch4-3d-py"
    assert not np.array_equal(c["u1"], b["u1"])


def test_rhs_and_shape_checks(base):
    p = plant()
    np.testing.assert_allclose(p.rhs(0.5, [0.1, 0.2, 0.3], [1.0, 0.0, 0.0]),
                               ch4_3d(0.5, [0.1, 0.2, 0.3], [1.0, 0.0, 0.0]))
    assert p.channels == 3 and p.n_states == 3
    with pytest.raises(ValueError, match="initial_state"):
        base.with_plant(p, [0.0, 0.0])
    one = lacs.Plant.from_callable(lambda t, x, u: [x[1], u[0]], 2, 1, channels=[(0, 1)])
    with pytest.raises(ValueError, match="1 channel"):
        base.with_plant(one, [0.0, 0.0])
    with pytest.raises(ValueError, match="not a state index"):
        lacs.Plant.from_callable(lambda t, x, u: x, 2, 1, channels=[(0, 5)])


def test_errors_in_the_callable_are_raised_and_sweeps_refuse(base):
    def boom(t, x, u):
        raise RuntimeError("boom at t = %g" % t)

    with pytest.raises(RuntimeError, match="boom"):
        lacs.run(base.with_plant(lacs.Plant.from_callable(boom, 3, 3), [0.0, 0.0, 0.0]))
    short = lacs.Plant.from_callable(lambda t, x, u: [0.0, 0.0], 3, 3)
    with pytest.raises(ValueError, match="2 values for 3 states"):
        lacs.run(base.with_plant(short, [0.0, 0.0, 0.0]))
    sc = base.with_plant(plant(), [0.0, 0.0, 0.0])
    with pytest.raises(lacs.AnalysisError, match="Python"):
        lacs.sweep(sc, {"gamma": [1e5, 2e5]}, "rmsd")
    with pytest.raises(TypeError, match="pickled"):
        pickle.dumps(sc)
