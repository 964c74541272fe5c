"""Front-end-neutral state: the scene, its recompute, edits, sketches, lessons, playback (docs/design.md §5)."""
