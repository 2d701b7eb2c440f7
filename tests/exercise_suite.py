"""The standard tests of a chapter's exercises, shared by every ``test_exercises_*.py``.

``exercise_suite(CHAPTER, REFERENCES, WRONG)`` returns four test functions; a test module
binds them to module-level names so that pytest collects them:

* every exercise the chapter registers has reference and wrong solutions here;
* every reference solution passes every check;
* every wrong solution fails at least one check (a checker that cannot fail is a defect);
* every check is failed by at least one wrong solution (no check that never bites).

``REFERENCES`` maps an exercise name to a solution or a list of solutions; ``WRONG`` maps
it to a list or a ``{label: solution}`` dict of deliberately wrong ones.

``hint_suite(DERIVATIONS, NAMES)`` returns two more:

* every typical wrong answer gets its own hint: ``DERIVATIONS`` maps an exercise name to
  ``{label: (answer, words)}``, and some failed check of ``answer`` must say ``words``;
* an untouched stub (``raise NotImplementedError``) of every exercise of ``NAMES`` is
  reported as not attempted.
"""

from __future__ import annotations

import pytest

from ddg.exercises import _REGISTRY, check, list_exercises


def _as_list(x):
    return list(x) if isinstance(x, (list, tuple)) else [x]


def _labelled(x):
    if isinstance(x, dict):
        return list(x.items())
    return [(getattr(f, "__name__", f"wrong #{k}"), f) for k, f in enumerate(_as_list(x))]


def exercise_suite(chapter: str, references: dict, wrong: dict, *, min_checks: int = 3,
                   min_exercises: int = 4):
    refs = [(n, k, f) for n, fs in references.items() for k, f in enumerate(_as_list(fs))]
    wrongs = [(n, label, f) for n, fs in wrong.items() for label, f in _labelled(fs)]

    def test_every_exercise_of_the_chapter_is_tested():
        names = {name for name, ch, _ in list_exercises() if ch == chapter}
        assert names == set(references) == set(wrong)
        assert len(names) >= min_exercises

    @pytest.mark.parametrize("name, k, fn", refs, ids=[f"{n}-{k}" for n, k, _ in refs])
    def test_reference_solution_passes(name, k, fn):
        report = check(name, fn, verbose=False)
        assert report.passed, str(report)
        assert report.n_passed == len(report.results) >= min_checks

    @pytest.mark.parametrize("name, label, fn", wrongs, ids=[f"{n}-{lab}" for n, lab, _ in wrongs])
    def test_wrong_solution_fails(name, label, fn):
        report = check(name, fn, verbose=False)
        assert not report.passed, f"wrong implementation {label!r} passes every check of {name!r}"
        assert all(msg for _, ok, msg in report.results if not ok), "a failed check must say why"

    @pytest.mark.parametrize("name", sorted(wrong))
    def test_every_check_is_failed_by_some_wrong_solution(name):
        n_checks = len(_REGISTRY[name].checks)
        bitten = [False] * n_checks
        for _, fn in _labelled(wrong[name]):
            for k, (_, ok, _) in enumerate(check(name, fn, verbose=False).results):
                bitten[k] |= not ok
        never = [_REGISTRY[name].checks[k][0] for k in range(n_checks) if not bitten[k]]
        assert not never, f"checks that no wrong implementation fails: {never}"

    return (test_every_exercise_of_the_chapter_is_tested, test_reference_solution_passes,
            test_wrong_solution_fails, test_every_check_is_failed_by_some_wrong_solution)


def hint_suite(derivations: dict, stub_names):
    hints = [(n, lab) for n, w in derivations.items() for lab in w]

    @pytest.mark.parametrize("name, label", hints)
    def test_typical_wrong_answer_gets_its_own_hint(name, label):
        answer, words = derivations[name][label]
        report = check(name, answer, verbose=False)
        assert report.status == "failed"
        messages = [msg for _, ok, msg in report.results if not ok]
        assert any(words in msg for msg in messages), messages

    @pytest.mark.parametrize("name", sorted(stub_names))
    def test_untouched_stub_is_not_attempted(name):
        def stub(*args):
            raise NotImplementedError  # your code here

        report = check(name, stub, verbose=False)
        assert report.status == "not attempted" and not report

    return test_typical_wrong_answer_gets_its_own_hint, test_untouched_stub_is_not_attempted
