"""The notebook front end: :class:`CablebotWidget`, an ipywidgets view (docs/design.md §5)."""

from .widget import CablebotWidget

__all__ = ["CablebotWidget"]
