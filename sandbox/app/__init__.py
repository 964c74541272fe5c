"""The pygame window: events to controller calls, and scripted headless runs (docs/design.md §5)."""
