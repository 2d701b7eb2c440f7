"""The exercise checker itself: reports, failures, hints, bad calls."""

from __future__ import annotations

import pytest

import ddg
from ddg import exercises


@pytest.fixture
def toy_exercise():
    ex = exercises.exercise("toy-square", "square a number", "Testing")
    @ex.add("squares 3", hint="multiply x by itself")
    def _(fn):
        assert fn(3) == 9, f"fn(3) returned {fn(3)!r}, expected 9"
    @ex.add("squares -2")
    def _(fn):
        assert fn(-2) == 4, "negative numbers"
    yield ex
    exercises._REGISTRY.pop("toy-square")


def test_correct_solution_passes(toy_exercise, capsys):
    report = ddg.exercises.check("toy-square", lambda x: x * x)
    assert report.passed and bool(report) and report.n_passed == 2
    assert "2/2 checks passed" in capsys.readouterr().out


def test_wrong_solution_fails_with_hint(toy_exercise):
    report = ddg.exercises.check("toy-square", lambda x: 2 * x, verbose=False)
    assert not report.passed and report.n_passed == 0
    text = str(report)
    assert "[FAIL] squares 3" in text and "expected 9" in text and "Hint: multiply x by itself" in text


def test_partially_right_solution(toy_exercise):
    report = ddg.exercises.check("toy-square", lambda x: x * abs(x), verbose=False)
    assert report.n_passed == 1 and not report.passed


def test_exceptions_in_the_readers_code_are_reported(toy_exercise):
    def stub(x):
        raise NotImplementedError
    report = ddg.exercises.check("toy-square", stub, verbose=False)
    assert not report.passed and report.status == "not attempted"
    assert "not attempted" in str(report) and "FAIL" not in str(report)

    def broken(x):
        return x / 0
    report = ddg.exercises.check("toy-square", broken, verbose=False)
    assert "ZeroDivisionError" in str(report)


def test_bad_calls(toy_exercise):
    with pytest.raises(KeyError, match="no exercise named 'nope'"):
        ddg.exercises.check("nope", lambda x: x)
    with pytest.raises(TypeError, match="needs a function or a sympy expression"):
        ddg.exercises.check("toy-square", 5)
    with pytest.raises(ValueError, match="registered twice"):
        exercises.exercise("toy-square", "again", "Testing")


def test_every_registered_exercise_has_checks():
    listing = ddg.exercises.list_exercises()
    for name, chapter, title in listing:
        assert exercises._REGISTRY[name].checks, name


def test_status_of_a_partly_stubbed_answer(toy_exercise):
    def half(x):
        if x < 0:
            raise NotImplementedError
        return x * x
    report = ddg.exercises.check("toy-square", half, verbose=False)
    assert report.status == "failed" and report.n_passed == 1


def test_status_passed_and_failed(toy_exercise):
    assert ddg.exercises.check("toy-square", lambda x: x * x, verbose=False).status == "passed"
    assert ddg.exercises.check("toy-square", lambda x: x, verbose=False).status == "failed"


def test_sympy_expressions_are_answers():
    import sympy as sp
    t = sp.symbols("t")
    ex = exercises.exercise("toy-derivative", "derivative of sin", "Testing")

    @ex.add("equals cos t on random points")
    def _(expr):
        f = sp.lambdify(t, expr, "numpy")
        assert abs(f(0.3) - __import__("math").cos(0.3)) < 1e-12, "not the derivative"
    try:
        assert ddg.exercises.check("toy-derivative", sp.diff(sp.sin(t), t), verbose=False)
        assert not ddg.exercises.check("toy-derivative", sp.sin(t), verbose=False)
    finally:
        exercises._REGISTRY.pop("toy-derivative")
