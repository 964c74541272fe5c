"""The rules of the sandbox, once: every user action of the window and the notebook (docs/design.md §5)."""
