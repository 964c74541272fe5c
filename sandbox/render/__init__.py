"""Drawing through one Canvas interface: layers, canvases, labels, overlays, sheets, GIFs (docs/design.md §5)."""
