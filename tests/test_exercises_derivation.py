"""ddg.exercises._derivation: the one reader of derived formulas and its wrong-step messages."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ddg.exercises._derivation import formula, recognise, wrong_step

X = np.array([0.3, 1.1, 2.0])
Y = np.array([0.5, 0.7, 0.2])


@pytest.mark.parametrize("answer", [
    lambda a, b: a * np.sin(b),                                     # NumPy code
    lambda a, b: a * sp.sin(b),                                     # sympy functions of numbers
    lambda a, b: a * np.sin(b) if a > 0 else 0.0,                   # scalar code with an if
    sp.Symbol("alpha") * sp.sin(sp.Symbol("beta")),
    sp.Symbol("alpha", positive=True) * sp.sin(sp.Symbol("beta", real=True)),  # any assumptions
    sp.Lambda((sp.Symbol("p"), sp.Symbol("q")), sp.Symbol("p") * sp.sin(sp.Symbol("q"))),
])
def test_every_form_of_answer_gives_the_same_values(answer):
    got = formula(answer, ("alpha", "beta"))(X, Y)
    assert got.shape == (3,)
    np.testing.assert_allclose(got, X * np.sin(Y), rtol=1e-15, atol=0)


def test_names_match_without_underscores_and_by_spelling():
    f_x = sp.Symbol("f_x")
    np.testing.assert_array_equal(formula(2 * f_x, ("fx",))(X), 2 * X)
    np.testing.assert_array_equal(formula(2 * sp.Symbol("chi"), (("χ", "chi"), "n"))(X, Y), 2 * X)
    np.testing.assert_array_equal(formula(sp.Symbol("t") ** 2, ("h",))(X), X**2)  # one argument


def test_a_constant_broadcasts_and_a_foreign_symbol_is_named():
    np.testing.assert_array_equal(formula(sp.Integer(3), ("a", "b"))(X, Y), [3.0, 3.0, 3.0])
    with pytest.raises(AssertionError, match="uses the symbol 'z'"):
        formula(sp.Symbol("a") + sp.Symbol("z"), ("a", "b"))


def test_a_stub_stays_a_stub():
    def stub(a, b):
        raise NotImplementedError
    with pytest.raises(NotImplementedError):
        formula(stub, ("a", "b"))(X, Y)


def test_precise_evaluation_keeps_the_digits_that_floats_cancel():
    n = sp.Symbol("n")
    expr = 1 - sp.cos(sp.pi / n)
    N = np.array([1e7])
    exact = 2 * np.sin(np.pi / (2 * N)) ** 2
    assert abs(formula(expr, ("n",))(N)[0] / exact[0] - 1) > 1e-6   # float evaluation cancels
    assert abs(formula(expr, ("n",), precise=True)(N)[0] / exact[0] - 1) < 1e-14


def test_recognise_names_the_wrong_step_and_otherwise_the_worst_sample():
    want = X * np.sin(Y)
    recognise(want * (1 + 1e-12), want, [], "the value")
    with pytest.raises(AssertionError, match="a factor ½ is missing"):
        recognise(2 * want, want, [(2 * want, "a factor ½ is missing")], "the value")
    with pytest.raises(AssertionError, match="at sample 2 your answer gives"):
        recognise(want + [0, 0, 1], want, [(2 * want, "a factor ½")], "the value")
    with pytest.raises(AssertionError, match="NaN or infinite"):
        recognise([np.nan, 0, 0], want, [], "the value")
    with pytest.raises(AssertionError, match="expected"):
        recognise(want[:2], want, [], "the value")
    assert wrong_step(2 * want, [(lambda: 1 / 0, "skipped"), (lambda: 2 * want, "doubled")]) == "doubled"
