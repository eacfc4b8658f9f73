"""`make mutation`'s front end: mutmut mutates functions decorated only with
``numpy_defaults``, and still skips every other decorated function.

Needs mutmut (the ``mutation`` dependency group, which `make mutation` installs); skipped
where it is not installed.
"""

from __future__ import annotations

import collections
import importlib
import textwrap

import pytest

from rodrigues_site.mutation_run import let_through

pytest.importorskip("mutmut")

SOURCE = textwrap.dedent(
    """
    from rodrigues._engine import numpy_defaults

    def plain(x):
        return x + 1

    @numpy_defaults
    def wrapped(x):
        return x + 1

    @app.route("/x")
    def routed(x):
        return x + 1

    @numpy_defaults
    @other
    def twice(x):
        return x + 1

    @numpy_defaults
    def kept(x):  # pragma: no mutate block
        return x + 1
    """
)


def mutants_per_function() -> collections.Counter[str]:
    file_mutation = importlib.import_module("mutmut.mutation.file_mutation")
    mutated = file_mutation.mutate_file_contents("example.py", SOURCE)
    return collections.Counter(n.split("__mutmut")[0] for n in mutated.mutant_names)


def test_only_the_error_state_decorator_is_let_through(monkeypatch: pytest.MonkeyPatch) -> None:
    file_mutation = importlib.import_module("mutmut.mutation.file_mutation")
    cst = importlib.import_module("libcst")
    metadata = importlib.import_module("libcst.metadata")
    before = mutants_per_function()
    # mutmut alone skips every decorated function
    assert set(before) == {"x_plain"}
    monkeypatch.setattr(
        file_mutation.MutationVisitor,
        "_skip_node_and_children",
        file_mutation.MutationVisitor._skip_node_and_children,
    )
    let_through(file_mutation.MutationVisitor, cst, metadata.PositionProvider)
    after = mutants_per_function()
    # the wrapped function gets the plain one's mutants; the others stay skipped
    assert set(after) == {"x_plain", "x_wrapped"}
    assert after["x_wrapped"] == after["x_plain"] == before["x_plain"]


def test_the_mutated_module_keeps_the_decorator(monkeypatch: pytest.MonkeyPatch) -> None:
    file_mutation = importlib.import_module("mutmut.mutation.file_mutation")
    cst = importlib.import_module("libcst")
    metadata = importlib.import_module("libcst.metadata")
    monkeypatch.setattr(
        file_mutation.MutationVisitor,
        "_skip_node_and_children",
        file_mutation.MutationVisitor._skip_node_and_children,
    )
    let_through(file_mutation.MutationVisitor, cst, metadata.PositionProvider)
    code = file_mutation.mutate_file_contents("example.py", SOURCE).code
    # the trampoline that the public name now is runs under the decorator
    trampoline = code.index("def wrapped(")
    assert code.rindex("@numpy_defaults", 0, trampoline) > code.rindex("def ", 0, trampoline)
