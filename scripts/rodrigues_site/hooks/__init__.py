"""The MkDocs hooks, one job each; ``scripts/hooks/NAME.py`` re-exports ``NAME``'s events."""
