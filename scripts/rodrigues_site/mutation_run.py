"""``mutmut`` for `make mutation`, with the library's error-state decorator let through.

mutmut 3 leaves every decorated function unmutated: copying a function for its trampoline
would repeat a decorator's side effects (a route registered twice), and a decorator's
arguments run at definition time. `rodrigues._engine.numpy_defaults` has neither: it only
wraps the function in numpy's default error state. Since every public function but ``log``
carries it, mutmut skipped ``hat``, ``vee``, ``truncation_error``, ``rotate`` and the rest
without a word. Here a function whose only decorator is one of `MUTATED_DECORATORS` is
judged by mutmut's other rules, as if undecorated; its trampoline and its mutants keep the
decorator (wrapping twice in the default error state is wrapping once).

    python -m rodrigues_site.mutation_run run --max-children 1 [PATTERN ...]

takes mutmut's own arguments. mutmut (the ``mutation`` dependency group) is imported when
this runs, not when the module is imported.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any

#: Decorators that only wrap the call: copying the function repeats nothing, and they take no
#: argument that mutation could break at import.
MUTATED_DECORATORS = frozenset({"numpy_defaults"})


def let_through(visitor_class: Any, cst: Any, position_provider: Any) -> None:
    """Make ``visitor_class._skip_node_and_children`` judge a function decorated only with a
    decorator of `MUTATED_DECORATORS` by its other rules, as if undecorated."""
    skip = visitor_class._skip_node_and_children

    def skip_unless_let_through(self: Any, node: Any) -> bool:
        if not (
            isinstance(node, cst.FunctionDef)
            and len(node.decorators) == 1
            and isinstance(node.decorators[0].decorator, cst.Name)
            and node.decorators[0].decorator.value in MUTATED_DECORATORS
        ):
            return bool(skip(self, node))
        # A "pragma: no mutate block" on its line is looked up by the node itself, which the
        # undecorated copy judged below is not.
        position = self.get_metadata(position_provider, node, None)
        if position is not None and position.start.line in self._ignored_node_lines:
            return True
        return bool(skip(self, node.with_changes(decorators=[])))

    visitor_class._skip_node_and_children = skip_unless_let_through


def main() -> None:
    cst = importlib.import_module("libcst")
    file_mutation = importlib.import_module("mutmut.mutation.file_mutation")
    metadata = importlib.import_module("libcst.metadata")
    let_through(file_mutation.MutationVisitor, cst, metadata.PositionProvider)
    cli = importlib.import_module("mutmut.__main__").cli
    sys.argv[0] = "mutmut"
    sys.exit(cli())


if __name__ == "__main__":
    main()
